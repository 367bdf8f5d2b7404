// The SRBD setup from config and back from an archive's config_text.
#include "core/srbd/srbd_config.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

TEST(SrbdConfig, RoundTripThroughTheEffectiveText) {
  testing::ScratchDir dir("srbd_config");
  const auto ini = dir.path() / "jump.ini";
  std::ofstream(ini) << "[robot]\ndescription = "
                     << testing::source_path("config/robots/anymal.ini").string()
                     << "\n[gait]\nname = jump\nswing_steps = 20\ninitial_phase = 40 40 40 40\n"
                     << "[model]\nmu = 0.7\nbox_half_extent = 0.2 0.1 0.05\n"
                     << "[policy]\nattitude_kp = 123\n[episode]\non_fall = terminate\n"
                     << "[fitness]\nfall = 7\n";
  Config cfg("t", "t");
  add_srbd_options(cfg.options());
  const std::string path = ini.string();
  const char* argv[] = {"t", "--config", path.c_str(), "--model.k_foot", "0.3"};
  ASSERT_TRUE(cfg.parse(5, argv));
  const SrbdSetup a = srbd_setup(cfg);
  // An archive's text has other sections and top-level keys too.
  const std::string text = "seed = 4\nthreads = 2\n" + cfg.effective_text() +
                           "[map_elites]\ncells = 180\n[lcm]\nurl = memq://\n";
  const SrbdSetup b = srbd_setup_from_text(text);
  EXPECT_EQ(b.gait.name, "jump");
  EXPECT_EQ(b.gait.initial_phase, a.gait.initial_phase);
  EXPECT_EQ(b.gait.swing_steps, 20);
  EXPECT_DOUBLE_EQ(b.model.mu, 0.7);
  EXPECT_DOUBLE_EQ(b.model.k_foot_s, 0.3);
  EXPECT_EQ(b.model.box_half_extent, a.model.box_half_extent);
  EXPECT_DOUBLE_EQ(b.mapping.attitude_kp, 123);
  EXPECT_EQ(b.rules.on_fall, ViolationRule::terminate);
  EXPECT_DOUBLE_EQ(b.weights.fall, 7);
  EXPECT_EQ(b.robot_file, a.robot_file);
  const SrbdWorld world(b);
  EXPECT_EQ(world.runner().shape().num_params(), 207);
}

TEST(SrbdConfig, ShippedConfigsResolveTheRobotFromTheirText) {
  for (const char* name : {"config/evolver/trot.ini", "config/evolver/jump.ini"}) {
    std::ifstream in(testing::source_path(name));
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const SrbdSetup s = srbd_setup_from_text(text);
    EXPECT_TRUE(std::filesystem::exists(s.robot_file)) << name << ": " << s.robot_file;
    const SrbdWorld world(s);
    EXPECT_EQ(world.model().num_feet(), 4);
  }
}

TEST(SrbdConfig, TheControllersRobotWinsOverTheText) {
  // The controller's path (Controller::set_archive): its own robot file overrides the text's.
  const std::string robot = testing::source_path("config/robots/anymal.ini").string();
  const SrbdSetup s = srbd_setup_from_text(
      "seed = 1\n[robot]\ndescription = ../nowhere/robot.ini\n[gait]\nswing_steps = 20\n"
      "[evolver]\nunknown_key = 3\n",
      {}, "archive abc", robot);
  EXPECT_EQ(s.robot_file, robot);
  EXPECT_EQ(s.gait.swing_steps, 20);
  // Without the override the text's relative description is resolved against base_dir.
  const SrbdSetup t = srbd_setup_from_text("[robot]\ndescription = robots/x.ini\n", "/tmp/cfg");
  EXPECT_EQ(t.robot_file, "/tmp/cfg/robots/x.ini");
}

TEST(SrbdConfig, ErrorsNameTheArchive) {
  try {
    srbd_setup_from_text("[model]\nmu = -2\n", {}, "archive abc", "robot.ini");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("archive abc"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("model.mu"), std::string::npos) << e.what();
  }
}

TEST(SrbdConfig, BadValuesAreNamed) {
  try {
    srbd_setup_from_text("[model]\nmu = -2\n");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("model.mu"), std::string::npos) << e.what();
  }
}

TEST(SrbdConfig, PhasesBeyondAnIntAreNamedNotCast) {
  // 1e300 steps used to reach static_cast<int> (undefined behaviour; found by fuzzing).
  for (const char* phases : {"1e300 0 0 0", "inf 0 0 0", "nan 0 0 0", "-1 0 0 0"}) {
    try {
      srbd_setup_from_text(std::string("[gait]\ninitial_phase = ") + phases + "\n");
      ADD_FAILURE() << phases << ": no error";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("gait.initial_phase"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace evoloco
