// The simulator and the controller as separate processes over udpm LCM, inside a private
// network namespace: stand up, walk, stop and stand in lockstep; the robot side damps when the
// controller dies; the controller reports stale state and damps when the robot dies.
#include <gtest/gtest.h>
#include <evoloco/controller_status_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include "core/archive/archive_file.h"
#include "core/transport/lcm_bus.h"
#include "tests/support/archive_fixture.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using namespace std::chrono_literals;
using testing::Subprocess;

const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0";

struct Stack {
  // archive: a file to load; empty: the random-policy fixture.
  // ctrl_mode: the controller's control.mode when it differs from the simulator's.
  Stack(const std::string& mode, const std::string& tag, const std::string& archive = "",
        const std::string& ctrl_mode = "")
      : dir("ctrl-" + tag), bus({kUrl, ""}) {
    const std::string archive_file =
        archive.empty() ? (dir.path() / "archive.lcmbin").string() : archive;
    if (archive.empty()) save_archive(archive_file, testing::random_trot_archive());
    state_sub =
        bus.subscribe<robot_state_t>("ROBOT_STATE", [this](const robot_state_t& s, int64_t) {
          state = s;
          ++states;
        });
    status_sub = bus.subscribe<controller_status_t>("CONTROLLER_STATUS",
                                                    [this](const controller_status_t& s, int64_t) {
                                                      status = s;
                                                      ++statuses;
                                                    });
    sim = std::make_unique<Subprocess>(
        std::vector<std::string>{testing::bin_path("evoloco-simulator").string(), "--config",
                                 testing::source_path("config/simulator.ini").string(),
                                 "--sim.mode", mode, "--lcm.url", kUrl},
        dir.path() / "sim.log");
    ctrl = std::make_unique<Subprocess>(
        std::vector<std::string>{testing::bin_path("evoloco-controller").string(), "--config",
                                 testing::source_path("config/controller.ini").string(),
                                 "--control.mode", ctrl_mode.empty() ? mode : ctrl_mode,
                                 "--lcm.url", kUrl, "--archive", archive_file,
                                 "--control.stand_up_s", "0.5", "--control.auto_stand", "true",
                                 // Not about the 20 ms stale timeout: a stall of this shared
                                 // machine must not end a real-time run in damping.
                                 "--control.state_timeout_ms", "200"},
        dir.path() / "ctrl.log");
  }
  bool wait_for(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    return testing::eventually(
        [&] {
          while (bus.handle_timeout_ms(0) > 0) {
          }
          bus.handle_timeout_ms(2);
          return pred();
        },
        timeout);
  }
  void select(int8_t command, int cell = 0, bool by_heading = false, double heading = 0) {
    policy_select_t m{};
    m.command = command;
    m.cell = cell;
    m.by_heading = by_heading;
    m.heading_rad = heading;
    for (int i = 0; i < 3; ++i) bus.publish("POLICY_SELECT", m);
  }
  double sim_time() const { return state.utime * 1e-6; }
  double height() const { return state.base_pos_world[2]; }
  std::string logs() const {
    return "simulator:\n" + testing::read_text(dir.path() / "sim.log") + "\ncontroller:\n" +
           testing::read_text(dir.path() / "ctrl.log");
  }

  testing::ScratchDir dir;
  LcmBus bus;
  LcmBus::Subscription state_sub, status_sub;
  robot_state_t state{};
  controller_status_t status{};
  int states = 0, statuses = 0;
  std::unique_ptr<Subprocess> sim, ctrl;
};

// A small trot archive evolved for this test (seeded, budget by evaluations: the same archive on
// every run and thread count), so the walk is a real evolved gait.
std::string evolve_small_archive(const testing::ScratchDir& dir) {
  const auto out = dir.path() / "evolved";
  Subprocess evolver(
      {testing::bin_path("evoloco-evolver").string(), "--config",
       testing::source_path("config/evolver/trot.ini").string(), "--seed", "1", "--budget-evals",
       "40000", "--threads", "2", "--out", out.string(), "--no-lcm", "--quiet"},
      dir.path() / "evolver.log");
  EXPECT_EQ(evolver.wait_for(300s).value_or(-1), 0);
  return (out / "archive.lcmbin").string();
}

TEST(ControllerProcess, StandsWalksHeadingZeroStopsAndStandsInLockstep) {
  ASSERT_TRUE(testing::udpm_available());
  testing::ScratchDir evolved("ctrl-evolve");
  const std::string archive = evolve_small_archive(evolved);
  ASSERT_TRUE(std::filesystem::exists(archive));
  Stack s("lockstep", "lockstep", archive);
  ASSERT_TRUE(s.wait_for([&] { return s.status.mode == controller_status_t::MODE_STAND; }, 30s))
      << s.logs();
  const double nominal = 0.497;
  ASSERT_TRUE(s.wait_for([&] { return s.sim_time() > 1.5; }, 30s));
  EXPECT_NEAR(s.height(), nominal, 0.03);
  const double x0 = s.state.base_pos_world[0], y0 = s.state.base_pos_world[1];

  s.select(policy_select_t::COMMAND_WALK, 0, /*by_heading=*/true, /*heading=*/0.0);
  ASSERT_TRUE(s.wait_for([&] { return s.status.mode == controller_status_t::MODE_WALK; }, 10s))
      << s.logs();
  // A cell walking about +x (cell 90 is heading 0; the walk starts with the cell whose first
  // second heads that way, then holds the heading).
  EXPECT_NEAR(s.status.active_cell, 90, 23);
  const double t0 = s.sim_time();
  ASSERT_TRUE(s.wait_for([&] { return s.sim_time() > t0 + 5.0; }, 60s));
  EXPECT_EQ(s.status.mode, +controller_status_t::MODE_WALK) << s.logs();
  EXPECT_FALSE(s.state.flags & robot_state_t::FLAG_FALLEN);
  EXPECT_GT(s.height(), 0.35);
  // Clearly ahead: 0.3 m or more along +x, and more along x than sideways (the walk starts at
  // whichever tick the request arrives, so the margins are kept wide).
  const double dx = s.state.base_pos_world[0] - x0, dy = s.state.base_pos_world[1] - y0;
  std::printf("walked dx %.2f m, dy %.2f m in 5 s of heading 0\n", dx, dy);
  EXPECT_GT(dx, 0.3) << "dx " << dx << " dy " << dy;
  EXPECT_GT(dx, std::abs(dy)) << "dx " << dx << " dy " << dy;

  s.select(policy_select_t::COMMAND_STOP);
  ASSERT_TRUE(s.wait_for([&] { return s.status.mode == controller_status_t::MODE_STAND; }, 20s))
      << s.logs();
  const double t1 = s.sim_time();
  ASSERT_TRUE(s.wait_for([&] { return s.sim_time() > t1 + 1.0; }, 30s));
  EXPECT_EQ(s.status.mode, +controller_status_t::MODE_STAND);
  EXPECT_GT(s.height(), 0.40);
  EXPECT_FALSE(s.state.flags & robot_state_t::FLAG_WATCHDOG);
  EXPECT_EQ(s.state.rejected_out_of_order + s.state.rejected_stale + s.state.rejected_nonfinite +
                s.state.rejected_size,
            0);
  EXPECT_EQ(s.ctrl->stop(), 0);
  EXPECT_EQ(s.sim->stop(), 0);
}

TEST(ControllerProcess, GoesToAGoalAndStopsWithinTheToleranceInLockstep) {
  ASSERT_TRUE(testing::udpm_available());
  testing::ScratchDir evolved("ctrl-evolve-goto");
  const std::string archive = evolve_small_archive(evolved);
  Stack s("lockstep", "goto", archive);
  ASSERT_TRUE(s.wait_for([&] { return s.status.mode == controller_status_t::MODE_STAND; }, 30s))
      << s.logs();
  ASSERT_TRUE(s.wait_for([&] { return s.sim_time() > 1.5; }, 30s));
  policy_select_t m{};
  m.command = policy_select_t::COMMAND_GOTO;
  m.goal_x = 1.5;
  m.goal_y = 1.0;
  for (int i = 0; i < 3; ++i) s.bus.publish("POLICY_SELECT", m);
  ASSERT_TRUE(
      s.wait_for([&] { return s.status.goal_state == controller_status_t::GOAL_ACTIVE; }, 10s))
      << s.logs();
  ASSERT_TRUE(s.wait_for(
      [&] {
        return s.status.goal_state != controller_status_t::GOAL_ACTIVE &&
               s.status.mode == controller_status_t::MODE_STAND;
      },
      120s))
      << s.logs();
  EXPECT_EQ(s.status.goal_state, +controller_status_t::GOAL_REACHED) << s.status.refusal_text;
  const double d = std::hypot(s.state.base_pos_world[0] - 1.5, s.state.base_pos_world[1] - 1.0);
  std::printf("goto (1.5, 1.0): stopped %.3f m from the goal\n", d);
  EXPECT_LE(d, 0.25);
  EXPECT_NEAR(s.status.goal_distance_m, d, 0.05);
  EXPECT_FALSE(s.state.flags & robot_state_t::FLAG_FALLEN);
  EXPECT_EQ(s.ctrl->stop(), 0);
  EXPECT_EQ(s.sim->stop(), 0);
}

TEST(ControllerProcess, KillingTheControllerMidWalkMakesTheRobotDamp) {
  ASSERT_TRUE(testing::udpm_available());
  Stack s("real-time", "kill-ctrl");
  ASSERT_TRUE(s.wait_for([&] { return s.status.mode == controller_status_t::MODE_STAND; }, 30s))
      << s.logs();
  s.select(policy_select_t::COMMAND_WALK, 90);
  ASSERT_TRUE(s.wait_for([&] { return s.status.mode == controller_status_t::MODE_WALK; }, 10s))
      << s.logs();
  EXPECT_FALSE(s.state.flags & robot_state_t::FLAG_WATCHDOG);
  s.ctrl->signal(SIGKILL);
  EXPECT_TRUE(s.wait_for([&] { return (s.state.flags & robot_state_t::FLAG_WATCHDOG) != 0; }, 5s))
      << s.logs();
  EXPECT_EQ(s.sim->stop(), 0);
}

TEST(ControllerProcess, KillingTheSimulatorMakesTheControllerReportStaleStateAndDamp) {
  ASSERT_TRUE(testing::udpm_available());
  Stack s("real-time", "kill-sim");
  ASSERT_TRUE(s.wait_for([&] { return s.status.mode == controller_status_t::MODE_STAND; }, 30s))
      << s.logs();
  s.sim->signal(SIGKILL);
  EXPECT_TRUE(s.wait_for(
      [&] {
        return s.status.mode == controller_status_t::MODE_DAMP &&
               (s.status.faults & controller_status_t::FAULT_STALE_STATE);
      },
      5s))
      << s.logs();
  EXPECT_NE(s.status.fault_text.find("no robot state"), std::string::npos) << s.status.fault_text;
  EXPECT_EQ(s.ctrl->stop(), 0);
}

// State-triggered: each ROBOT_STATE of the real-time simulator starts a tick; the stale-state
// watchdog still damps when the robot goes silent.
TEST(ControllerProcess, StateTriggeredAnswersEveryStateStandsAndDampsWhenTheRobotIsSilent) {
  ASSERT_TRUE(testing::udpm_available());
  Stack s("real-time", "triggered", "", "state-triggered");
  ASSERT_TRUE(s.wait_for([&] { return s.status.mode == controller_status_t::MODE_STAND; }, 30s))
      << s.logs();
  ASSERT_TRUE(s.wait_for([&] { return s.sim_time() > 1.5; }, 30s));
  EXPECT_NEAR(s.height(), 0.497, 0.03);
  // The robot accepts the commands (they answer its states) and stands on them.
  EXPECT_GT(s.state.last_command_seq, 100) << s.logs();
  s.sim->signal(SIGKILL);
  EXPECT_TRUE(s.wait_for(
      [&] {
        return s.status.mode == controller_status_t::MODE_DAMP &&
               (s.status.faults & controller_status_t::FAULT_STALE_STATE);
      },
      5s))
      << s.logs();
  EXPECT_EQ(s.ctrl->stop(), 0);
}

}  // namespace
}  // namespace evoloco
