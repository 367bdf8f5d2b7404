#pragma once
// Watches a running stack on the bus: ROBOT_STATE, ROBOT_COMMAND and CONTROLLER_STATUS, with
// the receive time of each on CLOCK_MONOTONIC. While recording it collects
//   - state-to-command latency: a command's arrival minus the arrival of the state it answers
//     (matched by joint_command_t.state_seq = robot_state_t.seq): the delay a robot sees;
//   - command inter-arrival times (the loop period as the robot receives it);
//   - messages missing by seq, undecodable messages, robot-side rejections and watchdog trips,
//     controller faults.
#include <evoloco/controller_status_t.hpp>
#include <evoloco/joint_command_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/transport/lcm_bus.h"

namespace evoloco {

struct ProbeFigures {
  std::vector<double> latency_us;  ///< per command answering a state seen in the window
  /// The same latency from LCM's receive timestamps (ReceiveBuffer::recv_utime, taken when the
  /// datagram was read off the probe's socket), so the probe's own wake-up does not count.
  std::vector<double> bus_latency_us;
  std::vector<double> command_period_us;  ///< between consecutive commands
  int64_t states = 0, commands = 0, statuses = 0;
  int64_t states_missing = 0, commands_missing = 0;  ///< gaps in seq
  int64_t undecodable = 0;
  int64_t unmatched_commands = 0;  ///< answering a state the probe did not see (or too old)
  int64_t states_answered = 0;     ///< distinct states answered by at least one command
  int64_t watchdog_states = 0;     ///< states with FLAG_WATCHDOG
  int64_t fallen_states = 0;       ///< states with FLAG_FALLEN
  int64_t rejected_commands = 0;   ///< increase of the robot's rejection counters
  int64_t watchdog_trips = 0;      ///< states where FLAG_WATCHDOG appeared (rising edges)
  int64_t falls = 0;               ///< states where FLAG_FALLEN appeared
  int64_t stale_faults = 0;        ///< statuses where FAULT_STALE_STATE appeared
  double min_base_z_m = 1e9;       ///< lowest trunk height in the window
  double start_xy_m[2] = {0, 0}, end_xy_m[2] = {0, 0};  ///< trunk position, window start/end
  int32_t faults = 0;                                   ///< controller faults seen (OR of FAULT_*)
  std::string fault_text;                               ///< the text of the first fault seen
  int64_t first_ns = 0, last_ns = 0;                    ///< CLOCK_MONOTONIC, recording window
  double window_s() const { return (last_ns - first_ns) * 1e-9; }
};

/// "stale state, tilt" for a controller_status_t::faults mask; "none" for 0.
std::string fault_names(int32_t faults);

class StackProbe {
 public:
  /// expected_commands: reserve room so that recording does not reallocate.
  StackProbe(LcmBus& bus, size_t expected_commands);

  /// Dispatches what arrived, waiting at most timeout_ms.
  void spin(int timeout_ms);
  void set_recording(bool on);
  bool recording() const { return recording_; }

  const ProbeFigures& figures() const { return f_; }
  bool have_state() const { return states_seen_ > 0; }
  int64_t first_state_ns() const { return first_state_ns_; }
  int8_t mode() const { return mode_; }
  const robot_state_t& state() const { return state_; }
  const controller_status_t& status() const { return status_; }

  /// Detection of a fault injected at t_ns (CLOCK_MONOTONIC): the arrival of the first state
  /// with FLAG_WATCHDOG, and of the first CONTROLLER_STATUS with FAULT_STALE_STATE, at or after
  /// t_ns (-1 until seen). Recording or not.
  void arm_detection(int64_t t_ns);
  int64_t watchdog_seen_ns() const { return watchdog_seen_ns_; }
  int64_t stale_seen_ns() const { return stale_seen_ns_; }
  int64_t last_state_ns() const { return last_state_ns_; }

 private:
  void on_state(const lcm::ReceiveBuffer& rb);
  void on_command(const lcm::ReceiveBuffer& rb);
  void on_status(const lcm::ReceiveBuffer& rb);
  int64_t rejections() const;

  static constexpr size_t kRing = 4096;  ///< states remembered for matching (4 s at 1 kHz)
  LcmBus& bus_;
  std::vector<LcmBus::Subscription> subs_;
  robot_state_t state_{};
  joint_command_t command_{};
  controller_status_t status_{};
  std::array<int64_t, kRing> ring_seq_{};
  std::array<int64_t, kRing> ring_ns_{};
  std::array<int64_t, kRing> ring_recv_utime_{};
  std::array<bool, kRing> ring_answered_{};
  bool recording_ = false;
  int64_t states_seen_ = 0;
  int64_t first_state_ns_ = -1;
  int64_t last_state_seq_ = -1, last_command_seq_ = -1;
  int64_t last_command_ns_ = -1;
  int64_t rejections_at_start_ = 0;
  int8_t mode_ = -1;
  bool watchdog_before_ = false, fallen_before_ = false, stale_before_ = false;
  int64_t detect_from_ns_ = -1, watchdog_seen_ns_ = -1, stale_seen_ns_ = -1;
  int64_t last_state_ns_ = -1;
  ProbeFigures f_;
};

}  // namespace evoloco
