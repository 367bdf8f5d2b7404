#pragma once
// The simulator on the bus: publishes ROBOT_STATE, applies ROBOT_COMMAND, obeys SIM_CONTROL, in
// one of two timing modes.
//   real-time: one physics step per dt of CLOCK_MONOTONIC (absolute deadlines with
//     clock_nanosleep(TIMER_ABSTIME)); missed periods are skipped, not burst; the watchdog runs
//     on the wall clock. Reports its real-time factor and late steps to stderr.
//   lockstep: publishes state k and steps only once a command answering k (state_seq == k,
//     accepted or not) has arrived; the state is re-sent every resend period while waiting and
//     the run ends with an error after the timeout (or keeps waiting, by config). Commands
//     answering another state (late, duplicated) are ignored and counted. Deterministic under
//     any load and any loss, duplication or delay; the watchdog runs on simulated time.
#include <evoloco/sim_control_t.hpp>

#include <csignal>
#include <cstdint>

#include <Eigen/Dense>

#include "core/transport/lcm_bus.h"
#include "simulator/simulator.h"

namespace evoloco {

struct NodeOptions {
  enum class Mode { kRealTime, kLockstep };
  Mode mode = Mode::kRealTime;
  int publish_every = 1;           // physics steps per published state
  double duration_s = 0;           // s of simulated time, then exit 0; 0: run until a signal
  double report_s = 5;             // s of wall time between stderr reports (0: only at exit)
  int lockstep_timeout_ms = 2000;  // no answer for this long: error (or warning, see below)
  int lockstep_resend_ms = 100;    // re-send the awaited state this often
  bool lockstep_exit_on_timeout = true;
  Eigen::Vector3d push_force_world = Eigen::Vector3d::Zero();  // N, scripted push
  double push_duration_s = 0;                                  // s
  double push_at_s = -1;            // s of simulated time; < 0: no scripted push
  bool push_heading_frame = false;  // push force in the trunk's heading frame, not the world's
};

class SimNode {
 public:
  SimNode(Simulator& sim, LcmBus& bus, const NodeOptions& options);

  /// Runs until the duration ends, stop becomes non-zero, or a lockstep timeout. Returns the exit
  /// status: 0 ok, 3 lockstep timeout.
  int run(const volatile std::sig_atomic_t& stop);

 private:
  int run_realtime(const volatile std::sig_atomic_t& stop);
  int run_lockstep(const volatile std::sig_atomic_t& stop);
  void on_command(const joint_command_t& cmd);
  void on_control(const sim_control_t& msg);
  void publish_state();
  void step_once(int64_t clock_us);  // clock_us < 0: simulated time
  void drain();
  bool finished() const;
  void report(const char* when) const;

  Simulator& sim_;
  LcmBus& bus_;
  const NodeOptions options_;
  LcmBus::Subscription command_sub_;
  LcmBus::Subscription control_sub_;
  bool paused_ = false;
  bool reset_requested_ = false;
  bool push_done_ = false;
  int64_t awaited_seq_ = -1;
  bool answered_ = false;
  int64_t commands_ = 0;
  int64_t accepted_ = 0;
  int64_t reported_drops_ = 0;      // bus drops already named in reject_text
  int64_t controls_nonfinite_ = 0;  // SIM_CONTROL refused for a NaN or Inf value
  int64_t published_ = 0;
  int64_t late_answers_ = 0;  // lockstep: commands answering another state than the awaited one
  int64_t resends_ = 0;       // lockstep: the awaited state published again
  /// Real-time figures.
  int64_t start_wall_ns_ = 0;
  double start_sim_s_ = 0;
  int64_t late_steps_ = 0;
  int64_t skipped_periods_ = 0;
  int64_t max_late_ns_ = 0;
  int64_t steps_ = 0;
};

}  // namespace evoloco
