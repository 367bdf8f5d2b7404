// Fuzz target: the URDF loader (core/robot/robot_model.*: RobotModel::from_urdf_string) with the
// shipped robot's trunk, feet and nominal stance (config/robots/anymal.ini). RobotModelError is
// the expected outcome of a bad document; any other exception or crash is a finding. A model
// that loads keeps its promises: a joint per index, the nominal stance within the limits, and
// finite SRBD parameters (what the evolver and the controller build on).
#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  static const std::vector<std::string> feet{"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};
  static const std::vector<double> nominal_q{0, 0.4,  -0.8, 0, 0.4,  -0.8,
                                             0, -0.4, 0.8,  0, -0.4, 0.8};
  try {
    const auto robot = evoloco::RobotModel::from_urdf_string(xml, "base", feet, nominal_q, "fuzz");
    EVOLOCO_FUZZ_CHECK(robot.num_legs() == static_cast<int>(feet.size()), "legs");
    EVOLOCO_FUZZ_CHECK(robot.num_joints() == static_cast<int>(nominal_q.size()), "joints");
    for (int i = 0; i < robot.num_joints(); ++i) {
      const auto& j = robot.joints()[i];
      EVOLOCO_FUZZ_CHECK(robot.joint_index(j.name) == i, "joint index of %s", j.name.c_str());
      EVOLOCO_FUZZ_CHECK(robot.nominal_q()[i] >= j.lower && robot.nominal_q()[i] <= j.upper,
                         "nominal stance outside the limits of %s", j.name.c_str());
    }
    const evoloco::SrbdParameters p = robot.srbd_parameters();
    EVOLOCO_FUZZ_CHECK(std::isfinite(p.mass) && p.mass > 0 && p.com_body.allFinite() &&
                           p.inertia_com.allFinite() && std::isfinite(p.base_height),
                       "SRBD parameters of a loaded robot are not finite (mass %g)", p.mass);
  } catch (const evoloco::RobotModelError&) {
  }
  return 0;
}
