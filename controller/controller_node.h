#pragma once
// The controller on the bus: subscribes ROBOT_STATE, POLICY_SELECT and EVOLOCO_ARCHIVE,
// publishes ROBOT_COMMAND (every tick), SRBD_REFERENCE and CONTROLLER_STATUS.
//   real-time: a fixed-rate loop (core/timing/rate_loop.h) with absolute deadlines; each tick
//     takes the newest state; no state for state_timeout -> stale fault and damping; missed
//     periods are skipped and counted.
//   lockstep: one command per state received, sent as soon as the state arrives. A state
//     received again (the robot re-sends it when the answer was lost) gets the same command
//     again, re-stamped with a new seq, without a new tick; an older state arriving late (a
//     duplicate) is ignored. So a lost, duplicated or late message changes nothing in the run.
//   state-triggered: real time clocked by the robot's sensor loop, as hardware drivers with a
//     sensor-clocked loop run: each arriving ROBOT_STATE starts a tick at once (no waiting for
//     the controller's own clock); no state for state_timeout -> stale fault and damping; a
//     state that arrived but was never answered (seq gap: the controller was busy) counts as an
//     overrun; lateness is the time from the state's arrival to the tick.
// Messages are encoded into preallocated buffers: the loop itself does not allocate.
#include <evoloco/controller_status_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <csignal>
#include <vector>

#include "controller/controller.h"
#include "core/timing/tick_histogram.h"
#include "core/transport/lcm_bus.h"

namespace evoloco {

struct ControllerNodeOptions {
  enum class Mode { kRealTime, kLockstep, kStateTriggered };
  Mode mode = Mode::kRealTime;
  double state_timeout_s = 0.02;          // real-time: no fresh state for this long: fault, damping
  double lockstep_state_timeout_s = 2.0;  // lockstep: the same (the robot re-sends meanwhile)
  double status_rate_hz = 10;             // CONTROLLER_STATUS
  int reference_every = 10;               // SRBD_REFERENCE every N ticks (0: never)
  double duration_s = 0;                  // s, then exit; 0: until a signal
  double timing_warmup_s = 1.0;           // s after the first state before ticks enter TickTimes
};

// Per-tick timing over the whole run after the warm-up (histograms: no allocation per tick).
struct TickTimes {
  TickHistogram period{100'000};   // us, start of one tick to the start of the next
  TickHistogram compute{100'000};  // us, tick start (newest state taken) to command published
  // us, wake-up after the absolute deadline (real-time), after the state arrived (triggered)
  TickHistogram lateness{100'000};
  int64_t overruns = 0;        // periods skipped while recording
  int64_t first_tick_ns = -1;  // CLOCK_MONOTONIC of the first recorded tick
  int64_t last_tick_ns = -1;
  int64_t ticks() const { return compute.count(); }
  // Recorded ticks per second of wall time between the first and the last (0 when < 2 ticks).
  double rate_hz() const;
  // "key value" lines (ticks, rate_hz, overruns, period_us.p50, ...) for a report file.
  std::string report_text() const;
  // One line for stderr: rate, overruns, period/compute/lateness p50 p99 max.
  std::string summary() const;
};

class ControllerNode {
 public:
  ControllerNode(Controller& controller, LcmBus& bus, const ControllerNodeOptions& options);
  int run(const volatile std::sig_atomic_t& stop);
  const TickTimes& tick_times() const { return times_; }
  /// What was dropped before a tick saw it: the bus's counts per channel and kind, and decoded
  /// states refused here (a non-finite value, or older than the newest).
  std::string drop_text() const;
  int64_t lockstep_resends() const { return lockstep_resends_; }
  int64_t lockstep_late_states() const { return lockstep_late_; }

 private:
  void on_state(const robot_state_t& msg);
  void on_select(const policy_select_t& msg);
  void on_archive(const lcm::ReceiveBuffer& rb);
  void publish_command();
  void publish_status(int64_t now_us);
  template <class Msg>
  void publish(const char* channel, const Msg& msg);
  void record_timing(int64_t period_ns, int64_t compute_ns);

  Controller& controller_;
  LcmBus& bus_;
  const ControllerNodeOptions options_;
  std::vector<LcmBus::Subscription> subs_;
  robot_state_t state_{};      // newest state
  joint_command_t command_{};  // the command as sent
  bool have_state_ = false;
  bool fresh_state_ = false;      // a state arrived since the last tick
  int64_t state_recv_ns_ = 0;     // CLOCK_MONOTONIC when it arrived
  int64_t answered_seq_ = -1;     // lockstep: seq of the state the last tick answered
  int64_t lockstep_resends_ = 0;  // lockstep: commands re-sent for a state received again
  int64_t lockstep_late_ = 0;     // lockstep: late (older) states ignored
  int8_t last_mode_ = -1;
  int64_t last_status_ns_ = 0;
  int64_t ticks_ = 0;
  // Timing window for the status message.
  std::vector<double> period_us_, compute_us_;
  size_t window_n_ = 0;
  int64_t overruns_ = 0;
  double state_age_ms_ = 0;
  int64_t first_state_ns_ = -1;  // CLOCK_MONOTONIC of the first state
  int64_t states_nonfinite_ = 0;
  int64_t states_out_of_order_ = 0;
  int states_behind_ = 0;         // older states in a row
  int64_t last_ticked_seq_ = -1;  // state-triggered: seq of the last state answered
  TickTimes times_;
};

}  // namespace evoloco
