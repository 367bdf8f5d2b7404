<?xml version="1.0"?>
<!-- Simplified ANYmal B written by scripts/make-anymal-urdf from public figures. -->
<robot name="anymal">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="16.79"/>
      <inertia ixx="0.217" ixy="0" ixz="0" iyy="0.639" iyz="0" izz="0.624"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.531 0.27 0.24"/></geometry>
    </collision>
  </link>
  <link name="LF_HIP">
    <inertial>
      <origin xyz="0.04445 0.0287 0" rpy="0 0 0"/>
      <mass value="1.42"/>
      <inertia ixx="0.001775" ixy="0" ixz="0" iyy="0.00207083" iyz="0" izz="0.00207083"/>
    </inertial>
  </link>
  <link name="LF_THIGH">
    <inertial>
      <origin xyz="0 0.0654 -0.0875" rpy="0 0 0"/>
      <mass value="1.63"/>
      <inertia ixx="0.00914158" ixy="0" ixz="0" iyy="0.00914158" iyz="0" izz="0.001304"/>
    </inertial>
  </link>
  <link name="LF_SHANK">
    <inertial>
      <origin xyz="0.05 -0.01 -0.149" rpy="0 0 0"/>
      <mass value="0.21"/>
      <inertia ixx="0.00170275" ixy="0" ixz="0" iyy="0.00170275" iyz="0" izz="4.2e-05"/>
    </inertial>
  </link>
  <link name="LF_FOOT">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.14"/>
      <inertia ixx="5.3816e-05" ixy="0" ixz="0" iyy="5.3816e-05" iyz="0" izz="5.3816e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.031"/></geometry>
    </collision>
  </link>
  <joint name="LF_HAA" type="revolute">
    <parent link="base"/>
    <child link="LF_HIP"/>
    <origin xyz="0.277 0.116 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.72" upper="0.49" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="LF_HFE" type="revolute">
    <parent link="LF_HIP"/>
    <child link="LF_THIGH"/>
    <origin xyz="0.0635 0.041 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.6" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="LF_KFE" type="revolute">
    <parent link="LF_THIGH"/>
    <child link="LF_SHANK"/>
    <origin xyz="0 0.109 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="-0.1" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="LF_FOOT_JOINT" type="fixed">
    <parent link="LF_SHANK"/>
    <child link="LF_FOOT"/>
    <origin xyz="0.1 -0.02 -0.298" rpy="0 0 0"/>
  </joint>
  <link name="RF_HIP">
    <inertial>
      <origin xyz="0.04445 -0.0287 0" rpy="0 0 0"/>
      <mass value="1.42"/>
      <inertia ixx="0.001775" ixy="0" ixz="0" iyy="0.00207083" iyz="0" izz="0.00207083"/>
    </inertial>
  </link>
  <link name="RF_THIGH">
    <inertial>
      <origin xyz="0 -0.0654 -0.0875" rpy="0 0 0"/>
      <mass value="1.63"/>
      <inertia ixx="0.00914158" ixy="0" ixz="0" iyy="0.00914158" iyz="0" izz="0.001304"/>
    </inertial>
  </link>
  <link name="RF_SHANK">
    <inertial>
      <origin xyz="0.05 0.01 -0.149" rpy="0 0 0"/>
      <mass value="0.21"/>
      <inertia ixx="0.00170275" ixy="0" ixz="0" iyy="0.00170275" iyz="0" izz="4.2e-05"/>
    </inertial>
  </link>
  <link name="RF_FOOT">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.14"/>
      <inertia ixx="5.3816e-05" ixy="0" ixz="0" iyy="5.3816e-05" iyz="0" izz="5.3816e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.031"/></geometry>
    </collision>
  </link>
  <joint name="RF_HAA" type="revolute">
    <parent link="base"/>
    <child link="RF_HIP"/>
    <origin xyz="0.277 -0.116 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.49" upper="0.72" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="RF_HFE" type="revolute">
    <parent link="RF_HIP"/>
    <child link="RF_THIGH"/>
    <origin xyz="0.0635 -0.041 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.6" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="RF_KFE" type="revolute">
    <parent link="RF_THIGH"/>
    <child link="RF_SHANK"/>
    <origin xyz="0 -0.109 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="-0.1" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="RF_FOOT_JOINT" type="fixed">
    <parent link="RF_SHANK"/>
    <child link="RF_FOOT"/>
    <origin xyz="0.1 0.02 -0.298" rpy="0 0 0"/>
  </joint>
  <link name="LH_HIP">
    <inertial>
      <origin xyz="-0.04445 0.0287 0" rpy="0 0 0"/>
      <mass value="1.42"/>
      <inertia ixx="0.001775" ixy="0" ixz="0" iyy="0.00207083" iyz="0" izz="0.00207083"/>
    </inertial>
  </link>
  <link name="LH_THIGH">
    <inertial>
      <origin xyz="-0 0.0654 -0.0875" rpy="0 0 0"/>
      <mass value="1.63"/>
      <inertia ixx="0.00914158" ixy="0" ixz="0" iyy="0.00914158" iyz="0" izz="0.001304"/>
    </inertial>
  </link>
  <link name="LH_SHANK">
    <inertial>
      <origin xyz="-0.05 -0.01 -0.149" rpy="0 0 0"/>
      <mass value="0.21"/>
      <inertia ixx="0.00170275" ixy="0" ixz="0" iyy="0.00170275" iyz="0" izz="4.2e-05"/>
    </inertial>
  </link>
  <link name="LH_FOOT">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.14"/>
      <inertia ixx="5.3816e-05" ixy="0" ixz="0" iyy="5.3816e-05" iyz="0" izz="5.3816e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.031"/></geometry>
    </collision>
  </link>
  <joint name="LH_HAA" type="revolute">
    <parent link="base"/>
    <child link="LH_HIP"/>
    <origin xyz="-0.277 0.116 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.72" upper="0.49" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="LH_HFE" type="revolute">
    <parent link="LH_HIP"/>
    <child link="LH_THIGH"/>
    <origin xyz="-0.0635 0.041 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.2" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="LH_KFE" type="revolute">
    <parent link="LH_THIGH"/>
    <child link="LH_SHANK"/>
    <origin xyz="-0 0.109 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.1" upper="2.6" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="LH_FOOT_JOINT" type="fixed">
    <parent link="LH_SHANK"/>
    <child link="LH_FOOT"/>
    <origin xyz="-0.1 -0.02 -0.298" rpy="0 0 0"/>
  </joint>
  <link name="RH_HIP">
    <inertial>
      <origin xyz="-0.04445 -0.0287 0" rpy="0 0 0"/>
      <mass value="1.42"/>
      <inertia ixx="0.001775" ixy="0" ixz="0" iyy="0.00207083" iyz="0" izz="0.00207083"/>
    </inertial>
  </link>
  <link name="RH_THIGH">
    <inertial>
      <origin xyz="-0 -0.0654 -0.0875" rpy="0 0 0"/>
      <mass value="1.63"/>
      <inertia ixx="0.00914158" ixy="0" ixz="0" iyy="0.00914158" iyz="0" izz="0.001304"/>
    </inertial>
  </link>
  <link name="RH_SHANK">
    <inertial>
      <origin xyz="-0.05 0.01 -0.149" rpy="0 0 0"/>
      <mass value="0.21"/>
      <inertia ixx="0.00170275" ixy="0" ixz="0" iyy="0.00170275" iyz="0" izz="4.2e-05"/>
    </inertial>
  </link>
  <link name="RH_FOOT">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.14"/>
      <inertia ixx="5.3816e-05" ixy="0" ixz="0" iyy="5.3816e-05" iyz="0" izz="5.3816e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.031"/></geometry>
    </collision>
  </link>
  <joint name="RH_HAA" type="revolute">
    <parent link="base"/>
    <child link="RH_HIP"/>
    <origin xyz="-0.277 -0.116 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.49" upper="0.72" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="RH_HFE" type="revolute">
    <parent link="RH_HIP"/>
    <child link="RH_THIGH"/>
    <origin xyz="-0.0635 -0.041 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.2" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="RH_KFE" type="revolute">
    <parent link="RH_THIGH"/>
    <child link="RH_SHANK"/>
    <origin xyz="-0 -0.109 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.1" upper="2.6" effort="40.0" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="RH_FOOT_JOINT" type="fixed">
    <parent link="RH_SHANK"/>
    <child link="RH_FOOT"/>
    <origin xyz="-0.1 0.02 -0.298" rpy="0 0 0"/>
  </joint>
</robot>
