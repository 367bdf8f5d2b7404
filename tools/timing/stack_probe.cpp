#include "tools/timing/stack_probe.h"

#include <algorithm>

#include "core/timing/rate_loop.h"
#include "core/transport/message_codec.h"

namespace evoloco {

std::string fault_names(int32_t faults) {
  if (faults == 0) return "none";
  std::string out;
  const auto add = [&](int32_t bit, const char* name) {
    if (faults & bit) out += (out.empty() ? "" : ", ") + std::string(name);
  };
  add(controller_status_t::FAULT_STALE_STATE, "stale state");
  add(controller_status_t::FAULT_TILT, "tilt");
  add(controller_status_t::FAULT_LOW_BASE, "low base");
  add(controller_status_t::FAULT_ROBOT, "robot");
  const int32_t known = int32_t{controller_status_t::FAULT_STALE_STATE} +
                        controller_status_t::FAULT_TILT + controller_status_t::FAULT_LOW_BASE +
                        controller_status_t::FAULT_ROBOT;
  if (faults & ~known) out += (out.empty() ? "" : ", ") + std::string("other");
  return out;
}

StackProbe::StackProbe(LcmBus& bus, size_t expected_commands) : bus_(bus) {
  ring_seq_.fill(-1);
  f_.latency_us.reserve(expected_commands);
  f_.bus_latency_us.reserve(expected_commands);
  f_.command_period_us.reserve(expected_commands);
  subs_.push_back(
      bus_.subscribe_raw("ROBOT_STATE", [this](const lcm::ReceiveBuffer& rb) { on_state(rb); }));
  subs_.push_back(bus_.subscribe_raw("ROBOT_COMMAND",
                                     [this](const lcm::ReceiveBuffer& rb) { on_command(rb); }));
  subs_.push_back(bus_.subscribe_raw("CONTROLLER_STATUS",
                                     [this](const lcm::ReceiveBuffer& rb) { on_status(rb); }));
  // A probe that waits for a CPU must not lose messages in LCM's queue.
  for (auto& s : subs_) s.set_queue_capacity(1000);
}

void StackProbe::spin(int timeout_ms) {
  bus_.handle_timeout_ms(timeout_ms);
  while (bus_.handle_timeout_ms(0) > 0) {
  }
}

int64_t StackProbe::rejections() const {
  return int64_t{state_.rejected_stale} + state_.rejected_out_of_order + state_.rejected_nonfinite +
         state_.rejected_size + state_.rejected_gains;
}

void StackProbe::set_recording(bool on) {
  if (on && !recording_) {
    f_.first_ns = monotonic_ns();
    rejections_at_start_ = rejections();
    last_command_ns_ = -1;
    f_.start_xy_m[0] = f_.end_xy_m[0] = state_.base_pos_world[0];
    f_.start_xy_m[1] = f_.end_xy_m[1] = state_.base_pos_world[1];
  }
  if (!on && recording_) {
    f_.last_ns = monotonic_ns();
    f_.rejected_commands = rejections() - rejections_at_start_;
  }
  recording_ = on;
}

void StackProbe::arm_detection(int64_t t_ns) {
  detect_from_ns_ = t_ns;
  watchdog_seen_ns_ = stale_seen_ns_ = -1;
}

void StackProbe::on_state(const lcm::ReceiveBuffer& rb) {
  const int64_t now = monotonic_ns();
  if (decode_message(rb.data, rb.data_size, state_) != DecodeStatus::kOk) {
    if (recording_) ++f_.undecodable;
    return;
  }
  if (first_state_ns_ < 0) first_state_ns_ = now;
  ++states_seen_;
  const size_t slot = static_cast<size_t>(state_.seq) % kRing;
  ring_seq_[slot] = state_.seq;
  ring_ns_[slot] = now;
  ring_recv_utime_[slot] = rb.recv_utime;
  ring_answered_[slot] = false;
  if (recording_) {
    ++f_.states;
    if (last_state_seq_ >= 0 && state_.seq > last_state_seq_ + 1) {
      f_.states_missing += state_.seq - last_state_seq_ - 1;
    }
    if (state_.flags & robot_state_t::FLAG_WATCHDOG) ++f_.watchdog_states;
    if (state_.flags & robot_state_t::FLAG_FALLEN) ++f_.fallen_states;
    if ((state_.flags & robot_state_t::FLAG_WATCHDOG) && !watchdog_before_) ++f_.watchdog_trips;
    if ((state_.flags & robot_state_t::FLAG_FALLEN) && !fallen_before_) ++f_.falls;
    f_.min_base_z_m = std::min(f_.min_base_z_m, state_.base_pos_world[2]);
    f_.end_xy_m[0] = state_.base_pos_world[0];
    f_.end_xy_m[1] = state_.base_pos_world[1];
  }
  watchdog_before_ = (state_.flags & robot_state_t::FLAG_WATCHDOG) != 0;
  fallen_before_ = (state_.flags & robot_state_t::FLAG_FALLEN) != 0;
  if (watchdog_before_ && detect_from_ns_ >= 0 && now >= detect_from_ns_ && watchdog_seen_ns_ < 0)
    watchdog_seen_ns_ = now;
  last_state_ns_ = now;
  last_state_seq_ = state_.seq;
}

void StackProbe::on_command(const lcm::ReceiveBuffer& rb) {
  const int64_t now = monotonic_ns();
  if (decode_message(rb.data, rb.data_size, command_) != DecodeStatus::kOk) {
    if (recording_) ++f_.undecodable;
    return;
  }
  if (recording_) {
    ++f_.commands;
    if (last_command_seq_ >= 0 && command_.seq > last_command_seq_ + 1) {
      f_.commands_missing += command_.seq - last_command_seq_ - 1;
    }
    if (last_command_ns_ >= 0) f_.command_period_us.push_back((now - last_command_ns_) * 1e-3);
    last_command_ns_ = now;
    const size_t slot = static_cast<size_t>(command_.state_seq) % kRing;
    if (command_.state_seq >= 0 && ring_seq_[slot] == command_.state_seq) {
      if (ring_ns_[slot] >= f_.first_ns) {  // not a state from before the window
        f_.latency_us.push_back((now - ring_ns_[slot]) * 1e-3);
        f_.bus_latency_us.push_back(static_cast<double>(rb.recv_utime - ring_recv_utime_[slot]));
        if (!ring_answered_[slot]) ++f_.states_answered;
        ring_answered_[slot] = true;
      }
    } else {
      ++f_.unmatched_commands;
    }
  }
  last_command_seq_ = command_.seq;
}

void StackProbe::on_status(const lcm::ReceiveBuffer& rb) {
  if (decode_message(rb.data, rb.data_size, status_) != DecodeStatus::kOk) {
    if (recording_) ++f_.undecodable;
    return;
  }
  mode_ = status_.mode;
  const int64_t now = monotonic_ns();
  const bool stale = (status_.faults & controller_status_t::FAULT_STALE_STATE) != 0;
  if (stale && detect_from_ns_ >= 0 && now >= detect_from_ns_ && stale_seen_ns_ < 0)
    stale_seen_ns_ = now;
  if (recording_ && stale && !stale_before_) ++f_.stale_faults;
  stale_before_ = stale;
  if (recording_) {
    ++f_.statuses;
    // The first fault's text: the latched one (later texts may be refusals that follow it).
    if (status_.faults && !f_.faults) f_.fault_text = status_.fault_text;
    f_.faults |= status_.faults;
  }
}

}  // namespace evoloco
