#pragma once
// urdfdom poses as Eigen transforms (shared by the robot model and the ODE world builder).
#include <urdf_model/pose.h>
#include <Eigen/Geometry>

namespace evoloco {

inline Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() << pose.position.x, pose.position.y, pose.position.z;
  t.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return t;
}

}  // namespace evoloco
