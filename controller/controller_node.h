#pragma once
// The controller on the bus: subscribes ROBOT_STATE, POLICY_SELECT and EVOLOCO_ARCHIVE,
// publishes ROBOT_COMMAND (every tick), SRBD_REFERENCE and CONTROLLER_STATUS.
//   real-time: a fixed-rate loop (core/timing/rate_loop.h) with absolute deadlines; each tick
//     takes the newest state; no state for state_timeout -> stale fault and damping; missed
//     periods are skipped and counted.
//   lockstep: one command per state received, sent as soon as the state arrives.
// Messages are encoded into preallocated buffers: the loop itself does not allocate.
#include <evoloco/controller_status_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <csignal>
#include <vector>

#include "controller/controller.h"
#include "core/transport/lcm_bus.h"

namespace evoloco {

struct ControllerNodeOptions {
  enum class Mode { kRealTime, kLockstep };
  Mode mode = Mode::kRealTime;
  double state_timeout_s = 0.05;  // no fresh state for this long: fault, damping
  double status_rate_hz = 10;     // CONTROLLER_STATUS
  int reference_every = 10;       // SRBD_REFERENCE every N ticks (0: never)
  double duration_s = 0;          // s, then exit; 0: until a signal
};

class ControllerNode {
 public:
  ControllerNode(Controller& controller, LcmBus& bus, const ControllerNodeOptions& options);
  int run(const volatile std::sig_atomic_t& stop);

 private:
  void on_state(const lcm::ReceiveBuffer& rb);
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
  robot_state_t state_;      // newest state (decoded in place)
  joint_command_t command_;  // the command as sent
  bool have_state_ = false;
  bool fresh_state_ = false;     // a state arrived since the last tick
  int64_t state_recv_ns_ = 0;    // CLOCK_MONOTONIC when it arrived
  std::vector<uint8_t> buffer_;  // encode buffer, sized once
  int8_t last_mode_ = -1;
  int64_t last_status_ns_ = 0;
  int64_t ticks_ = 0;
  // Timing window for the status message.
  std::vector<double> period_us_, compute_us_;
  size_t window_n_ = 0;
  int64_t overruns_ = 0;
  double state_age_ms_ = 0;
};

}  // namespace evoloco
