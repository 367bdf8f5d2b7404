// The real evoloco-simulator process over LCM (udpm inside scripts/netns-run), driven by a
// controller loop in the test that answers every robot_state_t with a joint_command_t.
#include <gtest/gtest.h>
#include <evoloco/joint_command_t.hpp>
#include <evoloco/robot_state_t.hpp>
#include <evoloco/sim_control_t.hpp>

#include <chrono>
#include <csignal>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/transport/lcm_bus.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using namespace std::chrono_literals;
using testing::bin_path;
using testing::ScratchDir;
using testing::source_path;
using testing::Subprocess;

using testing::read_text;

std::vector<std::string> simulator_argv(const std::string& suffix, std::vector<std::string> extra) {
  std::vector<std::string> argv = {bin_path("evoloco-simulator").string(), "--config",
                                   source_path("config/simulator.ini").string(),
                                   "--lcm.channel_suffix=" + suffix, "--sim.report_period=0"};
  // A loaded CI machine must not end a lockstep run: long timeout unless the test sets one.
  bool has_timeout = false;
  for (const auto& e : extra) has_timeout |= e.rfind("--lockstep.timeout_ms", 0) == 0;
  if (!has_timeout) argv.push_back("--lockstep.timeout_ms=30000");
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// Joint PD at the nominal stance, answering each new state once (re-sent states are ignored).
class ControllerLoop {
 public:
  explicit ControllerLoop(const std::string& suffix)
      : robot_(RobotModel::load(source_path("config/robots/anymal.ini"))),
        bus_({.url = "", .channel_suffix = suffix}) {
    const int n = robot_.num_joints();
    cmd_.num_joints = n;
    cmd_.mode = joint_command_t::MODE_IMPEDANCE;
    cmd_.tau_ff.assign(n, 0.0);
    cmd_.q_des.assign(robot_.nominal_q().data(), robot_.nominal_q().data() + n);
    cmd_.qd_des.assign(n, 0.0);
    cmd_.kp.assign(n, 200.0);
    cmd_.kd.assign(n, 4.0);
    sub_ = bus_.subscribe<robot_state_t>("ROBOT_STATE",
                                         [this](const robot_state_t& s, int64_t) { on_state(s); });
    sub_.set_queue_capacity(1000);
  }

  // Called with the command about to answer a state; may change it.
  std::function<void(joint_command_t&, const robot_state_t&)> shape;
  // Called after each new state (e.g. to send SIM_CONTROL).
  std::function<void(const robot_state_t&)> on_new_state;
  // Called for every state received, re-sent ones included.
  std::function<void(const robot_state_t&)> on_any_state;

  // Serves until the process exits (or the timeout); returns its exit status.
  std::optional<int> serve(Subprocess& sim, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (sim.running() && std::chrono::steady_clock::now() < end) bus_.handle_timeout_ms(20);
    // The last state is published just before the process exits, and on a busy machine its
    // datagram can reach the socket after the exit is seen: drain until 100 ms of quiet.
    while (bus_.handle_timeout_ms(100) > 0) {
    }
    return sim.wait_for(100ms);
  }

  const std::vector<robot_state_t>& states() const { return states_; }
  const RobotModel& robot() const { return robot_; }
  LcmBus& bus() { return bus_; }

 private:
  void on_state(const robot_state_t& s) {
    if (on_any_state) on_any_state(s);
    if (s.seq <= last_answered_) return;
    last_answered_ = s.seq;
    states_.push_back(s);
    if (on_new_state) on_new_state(s);
    joint_command_t c = cmd_;
    c.utime = s.utime;
    c.seq = next_seq_++;
    c.state_seq = s.seq;
    if (shape) shape(c, s);
    bus_.publish("ROBOT_COMMAND", c);
  }

  RobotModel robot_;
  LcmBus bus_;
  LcmBus::Subscription sub_;
  joint_command_t cmd_;
  int64_t next_seq_ = 0;
  int64_t last_answered_ = -1;
  std::vector<robot_state_t> states_;
};

TEST(SimulatorProcess, LockstepStandsUnderAControllerLoopOverLcm) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  const ScratchDir dir("sim_stand");
  ControllerLoop controller("_stand");
  Subprocess sim(simulator_argv("_stand", {"--sim.mode=lockstep", "--sim.duration=3"}),
                 dir.path() / "sim.log");
  const auto status = controller.serve(sim, 60s);
  const std::string log = read_text(dir.path() / "sim.log");
  ASSERT_EQ(status, 0) << log;
  const auto& states = controller.states();
  ASSERT_EQ(states.size(), 3001u) << log;  // states 0..3000, each answered once
  for (size_t k = 0; k < states.size(); ++k) ASSERT_EQ(states[k].seq, static_cast<int64_t>(k));
  const robot_state_t& last = states.back();
  const double nominal_z = controller.robot().srbd_parameters().base_height;
  EXPECT_NEAR(last.base_pos_world[2], nominal_z, 0.02);
  EXPECT_LT(std::hypot(last.base_pos_world[0], last.base_pos_world[1]), 0.01);
  EXPECT_EQ(last.flags & robot_state_t::FLAG_FALLEN, 0);
  EXPECT_EQ(last.flags & robot_state_t::FLAG_WATCHDOG, 0);
  EXPECT_EQ(last.last_command_seq, 2999);  // the command answering state 2999 made state 3000
  EXPECT_EQ(last.rejected_stale + last.rejected_out_of_order + last.rejected_nonfinite +
                last.rejected_size + last.rejected_gains,
            0);
  for (int f = 0; f < last.num_feet; ++f) EXPECT_TRUE(last.foot_contact[f]) << f;
  EXPECT_NE(log.find("lockstep mode"), std::string::npos) << log;
}

// One lockstep run with a scripted push; the encoded states.
std::vector<std::vector<uint8_t>> lockstep_run(const std::string& suffix, const ScratchDir& dir) {
  ControllerLoop controller(suffix);
  controller.shape = [](joint_command_t& c, const robot_state_t& s) {
    for (int i = 0; i < c.num_joints; ++i) c.q_des[i] += 0.1 * std::sin(0.002 * s.seq + i);
  };
  Subprocess sim(
      simulator_argv(suffix, {"--sim.mode=lockstep", "--sim.duration=1.5", "--push.at=0.5",
                              "--push.force=60 30 0", "--push.duration=0.2"}),
      dir.path() / (suffix + ".log"));
  const auto status = controller.serve(sim, 60s);
  EXPECT_EQ(status, 0) << read_text(dir.path() / (suffix + ".log"));
  std::vector<std::vector<uint8_t>> out;
  for (robot_state_t s : controller.states()) {
    std::vector<uint8_t> bytes(s.getEncodedSize());
    s.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    out.push_back(std::move(bytes));
  }
  return out;
}

TEST(SimulatorProcess, TwoLockstepRunsWithTheSameCommandsAreIdentical) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  const ScratchDir dir("sim_det");
  const auto a = lockstep_run("_det_a", dir);
  const auto b = lockstep_run("_det_b", dir);
  ASSERT_EQ(a.size(), 1501u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << "state " << k;
}

TEST(SimulatorProcess, WatchdogTripsAndBadCommandsAreRejectedOverLcm) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  const ScratchDir dir("sim_wd");
  ControllerLoop controller("_wd");
  // Good commands up to state 300, then commands with a NaN: rejected, but they answer the
  // state, so lockstep goes on in simulated time and the watchdog (simulated time) trips.
  controller.shape = [](joint_command_t& c, const robot_state_t& s) {
    if (s.seq > 300) c.tau_ff[2] = std::nan("");
  };
  Subprocess sim(simulator_argv("_wd", {"--sim.mode=lockstep", "--sim.duration=0.4"}),
                 dir.path() / "sim.log");
  ASSERT_EQ(controller.serve(sim, 60s), 0) << read_text(dir.path() / "sim.log");
  const auto& states = controller.states();
  ASSERT_EQ(states.size(), 401u);
  int64_t tripped_at = -1;
  for (const auto& s : states) {
    if (s.seq <= 301) {
      EXPECT_EQ(s.flags & robot_state_t::FLAG_WATCHDOG,
                s.seq == 0 ? robot_state_t::FLAG_WATCHDOG : 0)
          << s.seq;
    }
    if (tripped_at < 0 && s.seq > 1 && (s.flags & robot_state_t::FLAG_WATCHDOG)) tripped_at = s.seq;
  }
  // The last accepted command answered state 300 (sim time 300 ms) and was applied from there.
  ASSERT_GT(tripped_at, 0);
  EXPECT_GE(tripped_at - 300, 20);
  EXPECT_LE(tripped_at - 300, 25);
  const robot_state_t& last = states.back();
  EXPECT_EQ(last.rejected_nonfinite, 99);  // states 301..399; the run ends at state 400
  EXPECT_EQ(last.last_command_seq, 300);
  EXPECT_TRUE(last.flags & robot_state_t::FLAG_CMD_REJECTED);
  EXPECT_NE(last.reject_text.find("non-finite"), std::string::npos) << last.reject_text;
}

TEST(SimulatorProcess, SimControlResetAndPushOverLcm) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  const ScratchDir dir("sim_ctl");
  ControllerLoop controller("_ctl");
  controller.on_new_state = [&](const robot_state_t& s) {
    sim_control_t c{};
    c.seq = s.seq;
    c.num_joints = 0;
    if (s.seq == 100) {
      c.command = sim_control_t::COMMAND_PUSH;
      c.push_force_world[0] = 50;
      c.push_duration_s = 0.05;
      controller.bus().publish("SIM_CONTROL", c);
    } else if (s.seq == 400) {
      c.command = sim_control_t::COMMAND_RESET;
      c.base_pos_world[0] = 1.0;
      c.base_pos_world[2] = 0.6;
      controller.bus().publish("SIM_CONTROL", c);
    }
  };
  Subprocess sim(simulator_argv("_ctl", {"--sim.mode=lockstep", "--sim.duration=0.45"}),
                 dir.path() / "sim.log");
  ASSERT_EQ(controller.serve(sim, 60s), 0) << read_text(dir.path() / "sim.log");
  bool pushed = false;
  const robot_state_t* after_reset = nullptr;
  const robot_state_t* before_reset = nullptr;
  for (const auto& s : controller.states()) {
    pushed |= (s.flags & robot_state_t::FLAG_PUSHING) != 0;
    if (!after_reset && s.base_pos_world[0] > 0.9) after_reset = &s;
    if (!after_reset) before_reset = &s;
  }
  EXPECT_TRUE(pushed);
  ASSERT_NE(after_reset, nullptr);
  ASSERT_NE(before_reset, nullptr);
  EXPECT_EQ(after_reset->seq, before_reset->seq + 1);  // the reset pose is a new state
  EXPECT_EQ(after_reset->utime, before_reset->utime);  // at the same simulated time
  EXPECT_NEAR(after_reset->base_pos_world[2], 0.6, 1e-9);
  EXPECT_NEAR(after_reset->q[1], controller.robot().nominal_q()[1], 1e-9);
}

TEST(SimulatorProcess, PauseHoldsLockstepUntilResume) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  const ScratchDir dir("sim_pause");
  ControllerLoop controller("_pause");
  int paused_states = 0;
  const auto send = [&](int8_t command) {
    sim_control_t c{};
    c.command = command;
    c.num_joints = 0;
    controller.bus().publish("SIM_CONTROL", c);
  };
  controller.on_new_state = [&](const robot_state_t& s) {
    if (s.seq == 50) send(sim_control_t::COMMAND_PAUSE);
  };
  controller.on_any_state = [&](const robot_state_t& s) {
    if (!(s.flags & robot_state_t::FLAG_PAUSED)) return;
    EXPECT_EQ(s.seq, 50);  // no step while paused
    if (++paused_states == 2) send(sim_control_t::COMMAND_RESUME);
  };
  Subprocess sim(simulator_argv("_pause", {"--sim.mode=lockstep", "--sim.duration=0.1",
                                           "--lockstep.resend_ms=20"}),
                 dir.path() / "sim.log");
  ASSERT_EQ(controller.serve(sim, 60s), 0) << read_text(dir.path() / "sim.log");
  EXPECT_GE(paused_states, 2);
  EXPECT_EQ(controller.states().size(), 101u);
  EXPECT_FALSE(controller.states().back().flags & robot_state_t::FLAG_PAUSED);
}

TEST(SimulatorProcess, PublishEveryNthStep) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  const ScratchDir dir("sim_every");
  ControllerLoop controller("_every");
  Subprocess sim(simulator_argv("_every", {"--sim.mode=lockstep", "--sim.duration=0.5",
                                           "--sim.publish_every=5"}),
                 dir.path() / "sim.log");
  ASSERT_EQ(controller.serve(sim, 60s), 0) << read_text(dir.path() / "sim.log");
  const auto& states = controller.states();
  ASSERT_EQ(states.size(), 101u);
  for (size_t k = 0; k < states.size(); ++k) {
    ASSERT_EQ(states[k].seq, static_cast<int64_t>(5 * k));
    ASSERT_EQ(states[k].utime, static_cast<int64_t>(5000 * k));
  }
  EXPECT_EQ(states.back().rejected_stale, 0);
  EXPECT_FALSE(states.back().flags & robot_state_t::FLAG_WATCHDOG);
}

TEST(SimulatorProcess, RealTimeModeReportsItsRealTimeFactorAndStopsOnSigterm) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  const ScratchDir dir("sim_rt");
  ControllerLoop controller("_rt");
  Subprocess sim(simulator_argv("_rt", {}), dir.path() / "sim.log");
  // Serve for about half a second of wall time, then stop the process.
  const auto end = std::chrono::steady_clock::now() + 500ms;
  while (std::chrono::steady_clock::now() < end) controller.bus().handle_timeout_ms(20);
  sim.signal(SIGTERM);
  const auto status = controller.serve(sim, 10s);
  const std::string log = read_text(dir.path() / "sim.log");
  EXPECT_EQ(status, 0) << log;
  EXPECT_GT(controller.states().size(), 10u);
  EXPECT_NE(log.find("real-time mode"), std::string::npos) << log;
  EXPECT_NE(log.find("real-time factor"), std::string::npos) << log;
  EXPECT_NE(log.find("late steps"), std::string::npos) << log;
}

TEST(SimulatorProcess, LockstepWithoutControllerTimesOutWithAClearError) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  const ScratchDir dir("sim_to");
  Subprocess sim(simulator_argv("_to", {"--sim.mode=lockstep", "--lockstep.timeout_ms=300"}),
                 dir.path() / "sim.log");
  const auto status = sim.wait_for(10s);
  const std::string log = read_text(dir.path() / "sim.log");
  EXPECT_EQ(status, 3) << log;
  EXPECT_NE(log.find("no command answering state 0"), std::string::npos) << log;
  EXPECT_NE(log.find("lockstep.timeout_ms"), std::string::npos) << log;
}

TEST(SimulatorProcess, BadConfigOrRobotGivesAClearError) {
  const ScratchDir dir("sim_bad");
  const auto run = [&](std::vector<std::string> extra) {
    Subprocess sim(simulator_argv("_bad", std::move(extra)), dir.path() / "bad.log");
    const auto status = sim.wait_for(10s);
    return std::make_pair(status.value_or(-1), read_text(dir.path() / "bad.log"));
  };
  auto [status, log] = run({"--contact.mu=-1"});
  EXPECT_EQ(status, 2);
  EXPECT_NE(log.find("contact.mu"), std::string::npos) << log;
  std::tie(status, log) = run({"--sim.mode=fast"});
  EXPECT_EQ(status, 2);
  EXPECT_NE(log.find("sim.mode"), std::string::npos) << log;
  EXPECT_NE(log.find("fast"), std::string::npos) << log;
  std::ofstream(dir.path() / "robot.ini")
      << "[robot]\nurdf = missing.urdf\ntrunk = base\nfeet = foot\nnominal_q = 0\n";
  std::tie(status, log) = run({"--robot.file=" + (dir.path() / "robot.ini").string()});
  EXPECT_EQ(status, 2);
  EXPECT_NE(log.find("missing.urdf"), std::string::npos) << log;
}

}  // namespace
}  // namespace evoloco
