// A kinematic stand-in for a robot driver, for the conformance checker's tests: it holds its
// joints still, publishes ROBOT_STATE at 1 kHz and applies and validates ROBOT_COMMAND as the
// contract says, unless told to break one clause:
//   fake-robot SUFFIX FLAW     FLAW: none | no-watchdog | accept-out-of-order |
//                                    accept-nonfinite | repeat-seq | no-clamp
// With none it must pass the checker (so a failure with a flaw is the flaw's doing).
#include <time.h>
#include <evoloco/joint_command_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"
#include "core/timing/monotonic_clock.h"
#include "core/transport/lcm_bus.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

bool finite(const std::vector<double>& v) {
  for (const double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace evoloco;
  if (argc != 4) {
    std::fprintf(stderr, "usage: fake-robot ROBOT_INI CHANNEL_SUFFIX FLAW\n");
    return 2;
  }
  const std::string flaw = argv[3];
  if (flaw != "none" && flaw != "no-watchdog" && flaw != "accept-out-of-order" &&
      flaw != "accept-nonfinite" && flaw != "repeat-seq" && flaw != "no-clamp") {
    std::fprintf(stderr, "fake-robot: unknown flaw '%s'\n", flaw.c_str());
    return 2;
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  const RobotModel robot = RobotModel::load(argv[1]);
  const int n = robot.num_joints();
  LcmBus bus({.url = "", .channel_suffix = argv[2]});

  robot_state_t s{};
  s.seq = 0;
  s.last_command_seq = -1;
  s.num_joints = n;
  s.joint_names = robot.joint_names();
  s.q.assign(robot.nominal_q().data(), robot.nominal_q().data() + n);
  s.qd.assign(n, 0.0);
  s.tau.assign(n, 0.0);
  s.base_pos_world[2] = 0.5;
  s.base_quat_world[0] = 1;
  s.num_feet = robot.num_legs();
  s.foot_names = robot.foot_names();
  s.foot_contact.assign(s.num_feet, true);
  s.foot_force_world.assign(s.num_feet, std::vector<double>(3, 0.0));
  s.flags = robot_state_t::FLAG_WATCHDOG;
  s.rejected_stale = s.rejected_out_of_order = s.rejected_nonfinite = s.rejected_size = 0;
  s.rejected_gains = 0;

  joint_command_t in_force{};
  bool have = false;
  int64_t accepted_at = 0;
  const auto on_command = [&](const joint_command_t& c, int64_t) {
    int32_t* counter = nullptr;
    const auto sized = [&](const std::vector<double>& v) {
      return static_cast<int>(v.size()) == n;
    };
    if (c.num_joints != n || !sized(c.tau_ff) || !sized(c.q_des) || !sized(c.qd_des) ||
        !sized(c.kp) || !sized(c.kd) ||
        (c.mode != joint_command_t::MODE_DAMPING && c.mode != joint_command_t::MODE_IMPEDANCE)) {
      counter = &s.rejected_size;
    } else if (flaw != "accept-nonfinite" &&
               (!finite(c.tau_ff) || !finite(c.q_des) || !finite(c.qd_des) || !finite(c.kp) ||
                !finite(c.kd))) {
      counter = &s.rejected_nonfinite;
    } else if ([&] {
                 for (int i = 0; i < n; ++i) {
                   if (c.kp[i] < 0 || c.kd[i] < 0) return true;
                 }
                 return false;
               }()) {
      counter = &s.rejected_gains;
    } else if (flaw != "accept-out-of-order" && c.seq <= s.last_command_seq) {
      counter = &s.rejected_out_of_order;
    } else if (c.state_seq > s.seq || s.seq - c.state_seq > 100) {
      // 100 states, not the simulator's 10: a checker 10 ms behind on a loaded CI machine
      // answers real states, and the checker's stale commands are 1000 states old.
      counter = &s.rejected_stale;
    }
    if (counter) {
      ++*counter;
      s.flags |= robot_state_t::FLAG_CMD_REJECTED;
      s.reject_text = "command seq " + std::to_string(c.seq) + " rejected";
      return;
    }
    s.flags &= ~robot_state_t::FLAG_CMD_REJECTED;
    in_force = c;
    have = true;
    accepted_at = monotonic_us();
    s.last_command_seq = c.seq;
  };
  auto sub = bus.subscribe<joint_command_t>("ROBOT_COMMAND", on_command);
  sub.set_queue_capacity(100);

  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  int64_t published = 0;
  while (!g_stop) {
    next.tv_nsec += 1'000'000;
    if (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    while (bus.handle_timeout_ms(0) > 0) {
    }
    const bool tripped = !have || (flaw != "no-watchdog" && monotonic_us() - accepted_at > 20'000);
    for (int i = 0; i < n; ++i) {
      s.tau[i] = tripped || in_force.mode == joint_command_t::MODE_DAMPING
                     ? -2.0 * s.qd[i]
                     : in_force.tau_ff[i] + in_force.kp[i] * (in_force.q_des[i] - s.q[i]) +
                           in_force.kd[i] * (in_force.qd_des[i] - s.qd[i]);
    }
    bool clamped = false;
    for (int i = 0; i < n && flaw != "no-clamp"; ++i) {
      const double limit = robot.joints()[i].effort_limit;
      if (limit > 0 && std::abs(s.tau[i]) > limit) {
        s.tau[i] = std::copysign(limit, s.tau[i]);
        clamped = true;
      }
    }
    s.flags = clamped ? (s.flags | robot_state_t::FLAG_TORQUE_CLAMPED)
                      : (s.flags & ~robot_state_t::FLAG_TORQUE_CLAMPED);
    s.flags = tripped ? (s.flags | robot_state_t::FLAG_WATCHDOG)
                      : (s.flags & ~robot_state_t::FLAG_WATCHDOG);
    // repeat-seq: every 100th state is published twice with the same seq.
    if (!(flaw == "repeat-seq" && published % 100 == 50)) ++s.seq;
    s.utime = monotonic_us();
    bus.publish("ROBOT_STATE", s);
    ++published;
  }
  return 0;
}
