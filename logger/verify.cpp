#include "logger/verify.h"

#include "core/transport/message_codec.h"

#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

namespace evoloco {

namespace {

bool same(double a, double b, double tolerance) {
  if (tolerance == 0.0) return std::memcmp(&a, &b, sizeof a) == 0 || a == b;  // NaN == NaN bits
  return std::fabs(a - b) <= tolerance;
}

std::optional<CommandDifference> diff(const char* field, double logged, double computed,
                                      double tolerance) {
  if (same(logged, computed, tolerance)) return std::nullopt;
  return CommandDifference{0, 0, field, logged, computed};
}

std::optional<CommandDifference> diff_array(const char* name, const std::vector<double>& logged,
                                            const std::vector<double>& computed, double tolerance) {
  for (size_t i = 0; i < logged.size() && i < computed.size(); ++i) {
    if (!same(logged[i], computed[i], tolerance)) {
      return CommandDifference{0, 0, std::string(name) + "[" + std::to_string(i) + "]", logged[i],
                               computed[i]};
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<CommandDifference> compare_commands(const joint_command_t& logged,
                                                  const joint_command_t& computed,
                                                  const VerifyOptions& o) {
  if (auto d = diff("state_seq", logged.state_seq, computed.state_seq, 0)) return d;
  if (o.compare_utime) {
    if (auto d = diff("utime", logged.utime, computed.utime, 0)) return d;
  }
  if (o.compare_seq) {
    if (auto d = diff("seq", logged.seq, computed.seq, 0)) return d;
  }
  if (auto d = diff("mode", logged.mode, computed.mode, 0)) return d;
  if (auto d = diff("num_joints", logged.num_joints, computed.num_joints, 0)) return d;
  const std::pair<const char*, const std::vector<double> joint_command_t::*> arrays[] = {
      {"tau_ff", &joint_command_t::tau_ff},
      {"q_des", &joint_command_t::q_des},
      {"qd_des", &joint_command_t::qd_des},
      {"kp", &joint_command_t::kp},
      {"kd", &joint_command_t::kd}};
  for (const auto& [name, member] : arrays) {
    if (auto d = diff_array(name, logged.*member, computed.*member, o.tolerance)) return d;
  }
  return std::nullopt;
}

VerifyResult verify_commands(const std::filesystem::path& log, const CommandProducer& producer,
                             const VerifyOptions& options) {
  VerifyResult r;
  LogReader reader(log);
  std::map<int64_t, joint_command_t> pending;  // computed, waiting for the logged command
  // Logged commands whose state is not (yet) in the log. On one machine the state and its
  // answer come from two processes; loopback multicast is queued per sending CPU, so the
  // logger can receive an answer just before its state.
  struct Early {
    joint_command_t command;
    int64_t offset;
  };
  std::map<int64_t, Early> early;
  int64_t newest_answered = INT64_MIN;
  const auto compare = [&](const joint_command_t& logged, const joint_command_t& computed,
                           int64_t offset) {
    ++r.compared;
    if (auto d = compare_commands(logged, computed, options)) {
      if (!r.first_difference) {
        d->state_seq = logged.state_seq;
        d->log_offset = offset;
        r.first_difference = std::move(d);
      }
    } else {
      ++r.matched;
    }
    newest_answered = std::max(newest_answered, logged.state_seq);
  };
  while (auto ev = reader.next()) {
    if (ev->channel == options.state_channel) {
      robot_state_t state;
      if (decode_message(ev->data.data(), ev->data.size(), state) != DecodeStatus::kOk) {
        ++r.undecodable;
        continue;
      }
      ++r.states;
      if (auto cmd = producer.command_for(state)) {
        const auto e = early.find(state.seq);
        if (e != early.end()) {
          compare(e->second.command, *cmd, e->second.offset);
          early.erase(e);
        } else {
          pending[state.seq] = std::move(*cmd);
        }
      }
    } else if (ev->channel == options.command_channel) {
      joint_command_t logged;
      if (decode_message(ev->data.data(), ev->data.size(), logged) != DecodeStatus::kOk) {
        ++r.undecodable;
        continue;
      }
      ++r.commands_logged;
      const auto it = pending.find(logged.state_seq);
      if (it == pending.end()) {
        // A second answer to the same seq stays unexpected; a first may precede its state.
        if (!early.emplace(logged.state_seq, Early{std::move(logged), ev->offset}).second) {
          ++r.unexpected;
        }
        continue;
      }
      compare(logged, it->second, ev->offset);
      pending.erase(it);
    } else if (producer.observe) {
      producer.observe(*ev);
    }
  }
  // Computed commands for states before the newest answered one should have been logged; the
  // ones after it may simply not have reached the log before it ended.
  for (const auto& [seq, _] : pending) {
    if (seq < newest_answered) ++r.missing;
  }
  r.unexpected += static_cast<int64_t>(early.size());
  r.log_error = reader.error();
  return r;
}

std::string VerifyResult::summary() const {
  std::ostringstream s;
  s.precision(17);
  s << states << " states, " << commands_logged << " logged commands, " << compared << " compared, "
    << matched << " equal, " << missing << " missing, " << unexpected << " unexpected";
  if (undecodable) s << ", " << undecodable << " undecodable";
  if (first_difference) {
    const auto& d = *first_difference;
    s << "\nfirst difference: command answering state seq " << d.state_seq << " (log byte offset "
      << d.log_offset << "): " << d.field << " logged " << d.logged << ", computed " << d.computed;
  }
  if (log_error) s << "\nlog error: " << *log_error;
  return s.str();
}

}  // namespace evoloco
