// Driving the robot (docs/controller.md "Driving") on the ODE robot coupled in process with a
// small archive evolved for this test (seeded, budget by evaluations: the same on every run).
#include "tools/mission/mission.h"

#include <gtest/gtest.h>

#include <cmath>

#include "controller/controller_options.h"
#include "core/archive/archive_file.h"
#include "simulator/simulator_options.h"
#include "tests/support/subprocess.h"
#include "tools/mission/robots.h"

namespace evoloco {
namespace {

using namespace std::chrono_literals;

const archive_t& evolved_archive() {
  static const archive_t a = [] {
    static testing::ScratchDir dir("mission-evolve");
    const auto out = dir.path() / "evolved";
    testing::Subprocess evolver(
        {testing::bin_path("evoloco-evolver").string(), "--config",
         testing::source_path("config/evolver/trot.ini").string(), "--seed", "1", "--budget-evals",
         "40000", "--threads", "2", "--out", out.string(), "--no-lcm", "--quiet"},
        dir.path() / "evolver.log");
    EXPECT_EQ(evolver.wait_for(300s).value_or(-1), 0);
    return load_archive(out / "archive.lcmbin");
  }();
  return a;
}

struct Rig {
  Rig() : cfg("mission_test", "test") {
    add_simulator_options(cfg.options());
    add_controller_options(cfg.options());
    cfg.options().add_options()("out", po::value<std::string>(), "");
    const std::string ini = testing::source_path("config/mission.ini").string();
    const std::string robot_file = testing::source_path("config/robots/anymal.ini").string();
    std::vector<std::string> args{"mission_test", "--config", ini, "--robot.file", robot_file};
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    cfg.parse(static_cast<int>(argv.size()), argv.data());
    robot = std::make_unique<RobotModel>(load_robot(cfg));
    sim = simulator_params(cfg);
    ctrl = controller_params(cfg, *robot, robot_file);
  }
  Config cfg;
  std::unique_ptr<RobotModel> robot;
  SimulatorParams sim;
  ControllerParams ctrl;
};

policy_select_t walk_heading(double deg) {
  policy_select_t m{};
  m.command = policy_select_t::COMMAND_WALK;
  m.by_heading = true;
  m.heading_rad = deg * M_PI / 180;
  return m;
}

void stand(InProcessRobot& r) {
  policy_select_t m{};
  m.command = policy_select_t::COMMAND_STAND;
  r.request(m);
  for (int i = 0; i < 300 && r.mode() != controller_status_t::MODE_STAND; ++i) r.advance(0.01);
  ASSERT_EQ(r.mode(), +controller_status_t::MODE_STAND) << r.status_text();
  r.advance(0.3);
}

TEST(Mission, ParsesPlansAndNamesTheBadStep) {
  const auto plan = parse_plan("walk 0 5; walk 90 5;goto 1 -2 45 ; stop");
  ASSERT_EQ(plan.size(), 4u);
  EXPECT_EQ(plan[1].heading_deg, 90);
  EXPECT_EQ(plan[2].kind, PlanStep::Kind::go_to);
  EXPECT_EQ(*plan[2].yaw_deg, 45);
  try {
    parse_plan("walk 0 5; walk ninety 5");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("walk ninety 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_plan("fly 3"), std::invalid_argument);
  EXPECT_THROW(parse_plan(" ; "), std::invalid_argument);
}

TEST(Mission, WorstWindowIsTheWorstTwoSecondsAfterTheFirst) {
  // Straight along +x, then for one second along +y: the windows over that second are off.
  std::vector<PathPoint> path;
  double x = 0, y = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 0.01;
    if (t > 6 && t <= 7)
      y += 0.005;
    else
      x += 0.005;
    path.push_back({t, x, y, 0});
  }
  const auto worst = worst_window_error_deg(path, 0, 1.0, 10.0, 2.0);
  ASSERT_TRUE(worst);
  EXPECT_NEAR(*worst, std::atan2(1.0, 1.0) * 180 / M_PI, 1.0);  // 1 m up over 1 m along
  EXPECT_NEAR(*worst_window_error_deg(path, 0, 1.0, 6.0, 2.0), 0.0, 1e-6);
  EXPECT_FALSE(worst_window_error_deg(path, 0, 9.0, 10.0, 2.0));  // no window fits
}

TEST(Mission, WalksThirtySecondsPastThePolicysEpisode) {
  Rig s;
  InProcessRobot r(*s.robot, s.sim, s.ctrl, evolved_archive());
  stand(r);
  r.request(walk_heading(0));
  const Eigen::Vector3d p0 = r.trunk_world();
  for (int i = 0; i < 3000; ++i) {
    r.advance(0.01);
    ASSERT_EQ(r.mode(), +controller_status_t::MODE_WALK)
        << "at " << i * 0.01 << " s: " << r.status_text();
  }
  EXPECT_FALSE(r.fallen());
  const Eigen::Vector3d p1 = r.trunk_world();
  std::printf("30 s of heading 0: (%.2f, %.2f) m\n", p1.x() - p0.x(), p1.y() - p0.y());
  EXPECT_GT(p1.x() - p0.x(), 3.0);  // 3 episodes of walking, well past the first
  EXPECT_GT(r.trunk_world().z(), 0.35);
}

TEST(Mission, SwitchesCellWhileWalkingAtTheNextCycleBoundary) {
  Rig s;
  InProcessRobot r(*s.robot, s.sim, s.ctrl, evolved_archive());
  stand(r);
  policy_select_t m{};
  m.command = policy_select_t::COMMAND_WALK;
  m.cell = 90;
  r.request(m);
  r.advance(0.01);
  ASSERT_EQ(r.mode(), +controller_status_t::MODE_WALK);
  r.advance(3.05);
  EXPECT_EQ(r.controller().active_cell(), 90);
  int other = -1;  // a filled neighbour with gait cycles
  for (int c = 93; c < 110 && other < 0; ++c)
    if (!r.controller().cycle_library()->cycles(c).empty()) other = c;
  ASSERT_GE(other, 0);
  m.cell = other;
  r.request(m);
  const double cycle_s = r.controller().cycle_library()->cycle_s();
  double switched_after = -1;
  for (int i = 0; i < 1000; ++i) {
    r.advance(0.001);
    ASSERT_EQ(r.mode(), +controller_status_t::MODE_WALK) << "the switch stopped the walk";
    if (r.controller().active_cell() == other) {
      switched_after = (i + 1) * 0.001;
      break;
    }
  }
  ASSERT_GT(switched_after, 0) << "no switch";
  EXPECT_LE(switched_after, cycle_s + 1e-6);
  r.advance(3.0);
  EXPECT_EQ(r.mode(), +controller_status_t::MODE_WALK);
  EXPECT_EQ(r.controller().active_cell(), other);
  EXPECT_FALSE(r.fallen());
}

TEST(Mission, ShortPlanHoldsEveryTwoSecondWindowWithinTenDegrees) {
  Rig s;
  InProcessRobot r(*s.robot, s.sim, s.ctrl, evolved_archive());
  MissionOptions o;
  o.progress = false;
  const MissionResult m = run_mission(r, parse_plan("walk 45 8; stop"), o);
  ASSERT_EQ(m.segments.size(), 2u);
  EXPECT_FALSE(m.fell);
  ASSERT_TRUE(m.segments[0].worst_window_error_deg);
  std::printf("walk 45 8: walked %.1f deg, worst window %.1f deg\n",
              *m.segments[0].walked_heading_deg, *m.segments[0].worst_window_error_deg);
  EXPECT_LE(*m.segments[0].worst_window_error_deg, 10.0);
  EXPECT_GT(m.segments[0].distance_m, 1.0);
  EXPECT_FALSE(m.goal_error_m);
}

TEST(Mission, GotoWithAFinalYawTurnsTowardsIt) {
  // The same goto with and without a final yaw of 90 deg: both reach the goal, the one with the
  // yaw stops turned further towards it (the cycle choice prefers cycles turning the yaw there).
  Rig s;
  MissionOptions o;
  o.progress = false;
  InProcessRobot plain(*s.robot, s.sim, s.ctrl, evolved_archive());
  const MissionResult a = run_mission(plain, parse_plan("goto 3 2"), o);
  InProcessRobot with_yaw(*s.robot, s.sim, s.ctrl, evolved_archive());
  const MissionResult b = run_mission(with_yaw, parse_plan("goto 3 2 90"), o);
  ASSERT_FALSE(a.fell);
  ASSERT_FALSE(b.fell);
  ASSERT_TRUE(a.goal_error_m && b.goal_error_m);
  ASSERT_TRUE(a.segments[0].final_yaw_deg && b.segments[0].final_yaw_deg);
  ASSERT_TRUE(b.segments[0].goal_yaw_error_deg);
  EXPECT_FALSE(a.segments[0].goal_yaw_error_deg);  // no yaw asked
  std::printf("goto 3 2: yaw %.1f deg, %.3f m off; goto 3 2 90: yaw %.1f deg, %.3f m off\n",
              *a.segments[0].final_yaw_deg, *a.goal_error_m, *b.segments[0].final_yaw_deg,
              *b.goal_error_m);
  EXPECT_LE(*a.goal_error_m, 0.25);
  EXPECT_LE(*b.goal_error_m, 0.25);
  EXPECT_GT(*b.segments[0].final_yaw_deg, *a.segments[0].final_yaw_deg + 10.0);
  // The error is unsigned: the turn may stop short of the asked yaw or overshoot it.
  EXPECT_NEAR(*b.segments[0].goal_yaw_error_deg, std::abs(90.0 - *b.segments[0].final_yaw_deg),
              1e-6);
}

TEST(Mission, AFallRefusesStandWithItsReasonUntilAReset) {
  Rig s;
  InProcessRobot r(*s.robot, s.sim, s.ctrl, evolved_archive());
  stand(r);
  // Knock it over: damp, then roll it onto its side.
  policy_select_t m{};
  m.command = policy_select_t::COMMAND_DAMP;
  r.request(m);
  for (int i = 0; i < 300 && r.trunk_world().z() > 0.1; ++i) r.advance(0.01);
  Simulator& sim = const_cast<Simulator&>(r.simulator());
  sim.push_heading(Eigen::Vector3d(0, 2500, 0), 0.3);
  r.advance(3.0);
  ASSERT_TRUE(r.fallen()) << "the push did not topple it";
  m.command = policy_select_t::COMMAND_STAND;
  r.request(m);
  const std::string why = r.controller().status().refusal_text;
  EXPECT_NE(why.find("stand refused"), std::string::npos) << why;
  EXPECT_NE(why.find("reset"), std::string::npos) << why;
  r.advance(1.0);
  EXPECT_NE(r.mode(), +controller_status_t::MODE_STAND);
  ASSERT_TRUE(r.reset());
  r.advance(0.2);
  EXPECT_FALSE(r.fallen());
  stand(r);
  EXPECT_EQ(r.mode(), +controller_status_t::MODE_STAND);
  EXPECT_GT(r.trunk_world().z(), 0.4);
}

}  // namespace
}  // namespace evoloco
