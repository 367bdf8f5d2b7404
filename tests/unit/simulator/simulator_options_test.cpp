#include "simulator/simulator_options.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

// Parses the simulator options from a command line; returns the error text ("" when none).
std::string error_of(std::vector<std::string> args) {
  args.insert(args.begin(), "evoloco-simulator");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    Config cfg("evoloco-simulator", "test");
    add_simulator_options(cfg.options());
    cfg.parse(static_cast<int>(argv.size()), argv.data());
    const SimulatorParams p = simulator_params(cfg);
    const Simulator sim(load_robot(cfg), p);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(SimulatorOptions, DefaultsBuildTheAnymalSimulator) {
  EXPECT_EQ(error_of({}), "");
  EXPECT_EQ(error_of({"--physics.stepper=quick", "--contact.mu=0.6"}), "");
}

TEST(SimulatorOptions, OptionsAreReadIntoTheParameters) {
  const char* argv[] = {"x", "--contact.mu=0.7", "--safety.watchdog_ms=30",
                        "--physics.stepper=quick", "--safety.fall_tilt_deg=90"};
  Config cfg("x", "test");
  add_simulator_options(cfg.options());
  cfg.parse(5, argv);
  const SimulatorParams p = simulator_params(cfg);
  EXPECT_EQ(p.world.mu, 0.7);
  EXPECT_NEAR(p.watchdog_s, 0.030, 1e-15);
  EXPECT_EQ(p.world.stepper, Stepper::kQuickStep);
  EXPECT_NEAR(p.fall_tilt_rad, M_PI / 2, 1e-15);
}

TEST(SimulatorOptions, BadValuesNameTheKey) {
  const std::string mu = error_of({"--contact.mu=-1"});
  EXPECT_NE(mu.find("contact.mu"), std::string::npos) << mu;
  EXPECT_NE(mu.find("-1"), std::string::npos) << mu;
  const std::string stepper = error_of({"--physics.stepper=fast"});
  EXPECT_NE(stepper.find("physics.stepper"), std::string::npos) << stepper;
  EXPECT_NE(stepper.find("fast"), std::string::npos) << stepper;
  const std::string dt = error_of({"--physics.dt=abc"});
  EXPECT_NE(dt.find("physics.dt"), std::string::npos) << dt;
  const std::string unknown = error_of({"--contact.muu=1"});
  EXPECT_NE(unknown.find("contact.muu"), std::string::npos) << unknown;
}

TEST(SimulatorOptions, BadRobotFilesNameTheFile) {
  const testing::ScratchDir dir("simopt");
  const std::string missing = error_of({"--robot.file=" + (dir.path() / "none.ini").string()});
  EXPECT_NE(missing.find("none.ini"), std::string::npos) << missing;

  // A robot file whose URDF is broken XML.
  std::ofstream(dir.path() / "broken.urdf") << "<robot name='x'><link name='base'>";
  std::ofstream(dir.path() / "robot.ini")
      << "[robot]\nurdf = broken.urdf\ntrunk = base\nfeet = foot\nnominal_q = 0\n";
  const std::string broken = error_of({"--robot.file=" + (dir.path() / "robot.ini").string()});
  EXPECT_NE(broken.find("broken.urdf"), std::string::npos) << broken;
}

}  // namespace
}  // namespace evoloco
