// The controller's option module: the control law's keys (per-joint gains expanded over the
// legs, errors naming the key) and the process's keys (the loop mode, and robot.file resolved
// relative to the config file, the rule evoloco-log verify shares through this module).
#include "controller/controller_options.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

const RobotModel& anymal() {
  static const RobotModel robot =
      RobotModel::load(resolve_project_path("config/robots/anymal.ini"));
  return robot;
}

void parse(Config& cfg, std::vector<std::string> args) {
  args.insert(args.begin(), "test");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  add_controller_process_options(cfg.options());
  cfg.parse(static_cast<int>(argv.size()), argv.data());
}

ControllerParams params(std::vector<std::string> args) {
  Config cfg("test", "controller options");
  parse(cfg, std::move(args));
  return controller_params(cfg, anymal(), "anymal.ini");
}

std::string error_of(std::vector<std::string> args) {
  try {
    Config cfg("test", "controller options");
    parse(cfg, std::move(args));
    controller_params(cfg, anymal(), "anymal.ini");
    controller_process_settings(cfg);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerOptions, GainsExpandFromOneValueOrOneLegToEveryJoint) {
  const ControllerParams one = params({"--impedance.kp=50"});
  ASSERT_EQ(one.kp.size(), 12);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(one.kp[j], 50.0);
  const ControllerParams leg = params({"--impedance.kd=1 2 3"});
  ASSERT_EQ(leg.kd.size(), 12);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(leg.kd[j], 1.0 + j % 3) << "joint " << j;
  const ControllerParams all = params({"--impedance.kp=1 2 3 4 5 6 7 8 9 10 11 12"});
  for (int j = 0; j < 12; ++j) EXPECT_EQ(all.kp[j], j + 1.0);
}

TEST(ControllerOptions, JumpDampingDefaultsAndCanFollowKd) {
  const ControllerParams d = params({});
  ASSERT_EQ(d.jump_kd.size(), 12);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(d.jump_kd[j], j % 3 == 0 ? 16.0 : 12.0) << j;
  EXPECT_EQ(params({"--impedance.jump_kd=same"}).jump_kd.size(), 0);
  EXPECT_NE(error_of({"--impedance.jump_kd=1 2"}).find("impedance.jump_kd"), std::string::npos);
}

TEST(ControllerOptions, RateAndChoicesAreRead) {
  const ControllerParams p = params({"--control.rate=500", "--impedance.contact_feedforward=full"});
  EXPECT_DOUBLE_EQ(p.dt_s, 0.002);
  EXPECT_EQ(p.contact_feedforward, ControllerParams::ContactFeedforward::full);
  EXPECT_EQ(p.robot_file, "anymal.ini");
}

TEST(ControllerOptions, BadValuesNameTheKey) {
  EXPECT_NE(error_of({"--impedance.kp=1 2"}).find("impedance.kp"), std::string::npos);
  EXPECT_NE(error_of({"--impedance.kd=-1"}).find("must not be negative"), std::string::npos);
  EXPECT_NE(error_of({"--control.rate=1"}).find("control.rate"), std::string::npos);
  EXPECT_NE(error_of({"--impedance.contact_feedforward=some"}).find("off, horizontal or full"),
            std::string::npos);
  EXPECT_NE(error_of({"--control.mode=fast"}).find("control.mode"), std::string::npos);
  // A declared payload beyond the estimate's bound (half the robot's mass) is refused, not
  // clipped; within it, it is read.
  EXPECT_NE(error_of({"--track.extra_mass_kg=100"}).find("track.extra_mass_kg"), std::string::npos);
  EXPECT_EQ(error_of({"--track.extra_mass_kg=6"}), "");
  EXPECT_EQ(params({"--track.extra_mass_kg=6"}).tracking.extra_mass_kg, 6.0);
  EXPECT_EQ(error_of({}), "");
}

TEST(ControllerOptions, ProcessSettingsAreRead) {
  Config cfg("test", "controller options");
  parse(cfg, {"--control.mode=lockstep", "--control.state_timeout_ms=50",
              "--control.auto_stand=true", "--realtime.cpu=1", "--timing.report=t.txt"});
  const ControllerProcessSettings s = controller_process_settings(cfg);
  EXPECT_EQ(s.mode_name, "lockstep");
  EXPECT_EQ(s.node.mode, ControllerNodeOptions::Mode::kLockstep);
  EXPECT_DOUBLE_EQ(s.node.state_timeout_s, 0.05);
  EXPECT_TRUE(s.auto_stand);
  EXPECT_EQ(s.realtime.cpu, 1);
  EXPECT_EQ(s.timing_report, "t.txt");
  EXPECT_TRUE(s.archive_file.empty());
}

TEST(ControllerOptions, RobotFileAndArchiveAreRelativeToTheConfigFile) {
  testing::ScratchDir dir("controller_options");
  const auto file = dir.path() / "controller.ini";
  std::ofstream(file) << "archive = runs/a.lcmbin\n[robot]\nfile = robots/r.ini\n";
  Config cfg("test", "controller options");
  parse(cfg, {"--config", file.string()});
  const ControllerProcessSettings s = controller_process_settings(cfg);
  EXPECT_EQ(s.robot_file, (dir.path() / "robots/r.ini").string());
  EXPECT_EQ(s.archive_file, (dir.path() / "runs/a.lcmbin").string());
}

}  // namespace
}  // namespace evoloco
