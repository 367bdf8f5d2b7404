#pragma once
// Conformance check of a robot process (the simulator in real-time mode, or a hardware driver)
// against the hardware contract (docs/lcm-interface.md), over LCM:
//
//   LcmBus bus({.url = "", .channel_suffix = ""});
//   RobotChecker checker(bus, CheckOptions{});
//   const std::vector<CheckResult> rows = checker.run();   // one row per contract clause
//   print_table(rows, stdout);
//
// The checker plays the controller: it streams joint_command_t at the command rate answering the
// newest robot_state_t, stops to let the watchdog trip, and injects one bad command at a time.
// Timing figures are measured on the checker's CLOCK_MONOTONIC at receipt, so they include the
// LCM latency; the watchdog lower bound cannot be broken by load (the robot receives a command
// after it is sent), the upper bound is judged on the best of several trials.
#include <evoloco/joint_command_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "core/robot/joint_impedance.h"
#include "core/timing/monotonic_clock.h"
#include "core/transport/lcm_bus.h"

namespace evoloco {

struct CheckOptions {
  double state_rate_hz = 1000;       // Hz, expected ROBOT_STATE rate
  double rate_tolerance = 0.10;      // relative tolerance on the mean state rate
  double command_rate_hz = 1000;     // Hz, rate of the checker's commands
  double watchdog_ms = 20;           // ms, the robot's watchdog time
  double watchdog_tolerance_ms = 5;  // ms, allowed trip delay beyond watchdog_ms (best trial)
  int watchdog_trials = 3;
  double startup_timeout_s = 10;         // s to wait for the first state
  double kp = 40;                        // N m/rad, gains of the checker's hold command
  double kd = 1;                         // N m s/rad
  double q_offset_rad = 0.02;            // rad, q_des = first q +- this (exercises the kp term)
  double law_tolerance_nm = 0.2;         // N m, + 2% of |tau|: measured tau vs the command law
  double damping_kd_max = 10;            // N m s/rad, bound on the robot's damping gain
  int64_t stale_age = 1000;              // states: a command answering newest - this is stale
  std::vector<std::string> joint_names;  // expected joint order; empty: not checked
  std::vector<double> effort_limits;     // N m per joint, for the clamp in the law; empty: none
  bool clamp = true;                     // run the torque clamp check (needs effort_limits)
  bool verbose = false;                  // progress lines on stderr
};

struct CheckResult {
  std::string name;
  bool pass = false;
  std::string detail;
};

class RobotChecker {
 public:
  RobotChecker(LcmBus& bus, const CheckOptions& options);
  std::vector<CheckResult> run();

 private:
  struct Received {
    robot_state_t state;
    int64_t recv_us;  // checker CLOCK_MONOTONIC
  };
  using Maker = std::function<joint_command_t()>;

  void on_state(const robot_state_t& s);
  /// Handles incoming states for duration_s; with make, sends its command every command period.
  /// until (optional) ends it early when it returns true for a newly received state, whose index
  /// in states_ is returned (-1: the duration ended).
  long pump(double duration_s, const Maker& make,
            const std::function<bool(const Received&)>& until = nullptr);
  /// The checker's good command: tau_ff_i = 0.5 + 0.1 i N m (a wrong joint order shows), q_des =
  /// first q +- q_offset, qd_des = 0, kp, kd; answers the newest state.
  joint_command_t good_command();
  void send(const joint_command_t& cmd);
  /// Expected torque of the good command at joint positions/velocities of state s (clamped).
  double law(int joint, const robot_state_t& s) const;
  /// Worst relative excess of |tau - law| over the tolerance, using the same and previous state
  /// (a robot computes tau from the state before or at its step). <= 0: matches.
  double law_error(const robot_state_t& prev, const robot_state_t& s) const;
  bool dissipative(const robot_state_t& prev, const robot_state_t& s) const;

  CheckResult check_startup();
  CheckResult check_form();
  std::vector<CheckResult> check_stream();
  std::vector<CheckResult> check_watchdog();
  CheckResult check_rejected_do_not_feed();
  /// 20 ms of commands with tau_ff of joint 0 at its limit + 10 N m: tau_0 must follow the law
  /// clamped to the limit, with FLAG_TORQUE_CLAMPED set while the clamp acts.
  CheckResult check_clamp();
  /// Sends one spoiled good command (tau_ff + 3 N m, then spoil) between good ones and checks
  /// that counter rises by one, FLAG_CMD_REJECTED and reject_text show it and it is not applied.
  /// The bytes to send for a spoiled command and the seq they carry (authentication rows).
  struct Wire {
    std::vector<uint8_t> bytes;
    int64_t seq;
  };
  using WireMaker = std::function<Wire(const joint_command_t& bad)>;
  CheckResult check_rejection(const std::string& name, int32_t robot_state_t::*counter,
                              const std::function<void(joint_command_t&)>& spoil,
                              const WireMaker& wire = nullptr);
  /// With a key: unauthenticated, forged, tampered and replayed commands are refused, counted
  /// and never applied.
  std::vector<CheckResult> check_authentication();
  CheckResult check_seq_order() const;

  LcmBus& bus_;
  const CheckOptions o_;
  LcmBus::Subscription sub_;
  std::vector<Received> states_;  // every state received, in order
  bool have_state_ = false;
  robot_state_t first_;
  int n_ = 0;
  std::vector<double> q_des_;
  int64_t seq_ = 0;  // the checker's command seq
  int64_t last_send_us_ = 0;
  int64_t last_good_seq_ = -1;
  std::vector<Wire> sent_;  // with a key: the newest good commands as sent, for the replay row
};

/// Prints "PASS|FAIL  name  detail" rows and a summary line.
void print_table(const std::vector<CheckResult>& rows, std::FILE* out);
bool all_passed(const std::vector<CheckResult>& rows);

}  // namespace evoloco
