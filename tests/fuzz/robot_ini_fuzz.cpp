// Fuzz target: the robot description loader (core/robot/robot_model.*: RobotModel::load), the
// robot INI every process reads (config/robots/anymal.ini). The input is the INI file, written
// next to a copy of the shipped URDF so that "urdf = anymal.urdf" resolves. RobotModelError is
// the expected outcome of a bad file; any other exception or crash is a finding.
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/robot/robot_model.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool copied = [] {
    std::filesystem::copy_file(EVOLOCO_SOURCE_DIR "/config/robots/anymal.urdf",
                               evoloco::fuzz::scratch_dir() / "anymal.urdf",
                               std::filesystem::copy_options::overwrite_existing);
    return true;
  }();
  (void)copied;
  const auto path = evoloco::fuzz::write_scratch("robot.ini", data, size);
  try {
    const auto robot = evoloco::RobotModel::load(path);
    EVOLOCO_FUZZ_CHECK(robot.num_joints() > 0 && robot.num_legs() > 0, "empty robot");
    for (int i = 0; i < robot.num_joints(); ++i) {
      const auto& j = robot.joints()[i];
      EVOLOCO_FUZZ_CHECK(robot.nominal_q()[i] >= j.lower && robot.nominal_q()[i] <= j.upper,
                         "nominal stance outside the limits of %s", j.name.c_str());
    }
  } catch (const evoloco::RobotModelError&) {
  }
  return 0;
}
