#include "logger/message_types.h"

#include "core/transport/message_codec.h"

#include <evoloco/archive_cell_t.hpp>
#include <evoloco/archive_t.hpp>
#include <evoloco/controller_status_t.hpp>
#include <evoloco/evolver_progress_t.hpp>
#include <evoloco/joint_command_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>
#include <evoloco/run_info_t.hpp>
#include <evoloco/sim_control_t.hpp>
#include <evoloco/srbd_reference_t.hpp>

#include <cmath>
#include <cstdio>

namespace evoloco {

namespace {

int64_t read_be64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<int64_t>(v);
}

std::string format(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);  // round-trips every double
  return buf;
}
std::string format(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));  // round-trips every float
  return buf;
}
std::string format(int64_t v) {
  return std::to_string(v);
}
std::string format(int32_t v) {
  return std::to_string(v);
}
std::string format(int8_t v) {
  return std::to_string(static_cast<int>(v));
}
std::string format(const std::string& v) {
  return v;
}  // CSV quoting is the writer's job

// Appends fields to a row; arrays get indexed names.
class RowBuilder {
 public:
  explicit RowBuilder(FlatRow& row) : row_(row) {}

  template <class T>
  void field(const std::string& name, const T& v) {
    row_.emplace_back(name, format(v));
  }
  template <class T>
  void array(const std::string& name, const std::vector<T>& v) {
    for (size_t i = 0; i < v.size(); ++i) field(indexed(name, i), v[i]);
  }
  template <class T, size_t N>
  void array(const std::string& name, const T (&v)[N]) {
    for (size_t i = 0; i < N; ++i) field(indexed(name, i), v[i]);
  }
  template <class T>
  void array(const std::string& name, const std::vector<std::vector<T>>& v) {
    for (size_t i = 0; i < v.size(); ++i) array(indexed(name, i), v[i]);
  }

 private:
  static std::string indexed(const std::string& name, size_t i) {
    return name + "[" + std::to_string(i) + "]";
  }
  FlatRow& row_;
};

// boolean fields are int8_t in the generated C++; these print them as 0/1 like the rest.
template <class Msg>
bool decode_exact(std::span<const uint8_t> payload, Msg& msg) {
  return decode_message(payload.data(), payload.size(), msg) == DecodeStatus::kOk;
}

// The authentication trailer: session, counter, utime and the MAC as 64 hex digits.
void flatten_auth(const auth_t& a, RowBuilder& r) {
  r.field("auth.session", a.session);
  r.field("auth.counter", a.counter);
  r.field("auth.utime", a.utime);
  std::string hex;
  for (const uint8_t b : a.mac) {
    static const char* digits = "0123456789abcdef";
    hex += digits[b >> 4];
    hex += digits[b & 15];
  }
  r.field("auth.mac", hex);
}

void flatten_fields(const robot_state_t& m, RowBuilder& r) {
  r.field("utime", m.utime);
  r.field("seq", m.seq);
  r.field("last_command_seq", m.last_command_seq);
  r.field("num_joints", m.num_joints);
  r.array("joint_names", m.joint_names);
  r.array("q", m.q);
  r.array("qd", m.qd);
  r.array("tau", m.tau);
  r.array("base_pos_world", m.base_pos_world);
  r.array("base_quat_world", m.base_quat_world);
  r.array("base_linvel_world", m.base_linvel_world);
  r.array("base_angvel_body", m.base_angvel_body);
  r.field("num_feet", m.num_feet);
  r.array("foot_names", m.foot_names);
  r.array("foot_contact", m.foot_contact);
  r.array("foot_force_world", m.foot_force_world);
  r.field("flags", m.flags);
  r.field("rejected_stale", m.rejected_stale);
  r.field("rejected_out_of_order", m.rejected_out_of_order);
  r.field("rejected_nonfinite", m.rejected_nonfinite);
  r.field("rejected_size", m.rejected_size);
  r.field("rejected_gains", m.rejected_gains);
  r.field("rejected_undecodable", m.rejected_undecodable);
  r.field("rejected_unauthenticated", m.rejected_unauthenticated);
  r.field("rejected_bad_mac", m.rejected_bad_mac);
  r.field("rejected_replayed", m.rejected_replayed);
  r.field("reject_text", m.reject_text);
  flatten_auth(m.auth, r);
}

void flatten_fields(const joint_command_t& m, RowBuilder& r) {
  r.field("utime", m.utime);
  r.field("seq", m.seq);
  r.field("state_seq", m.state_seq);
  r.field("mode", m.mode);
  r.field("num_joints", m.num_joints);
  r.array("tau_ff", m.tau_ff);
  r.array("q_des", m.q_des);
  r.array("qd_des", m.qd_des);
  r.array("kp", m.kp);
  r.array("kd", m.kd);
  flatten_auth(m.auth, r);
}

void flatten_fields(const srbd_reference_t& m, RowBuilder& r) {
  r.field("utime", m.utime);
  r.field("seq", m.seq);
  r.field("cell", m.cell);
  r.field("t_s", m.t_s);
  r.array("base_pos_world", m.base_pos_world);
  r.array("base_quat_world", m.base_quat_world);
  r.array("base_linvel_world", m.base_linvel_world);
  r.array("base_angvel_body", m.base_angvel_body);
  r.field("num_feet", m.num_feet);
  r.array("foot_pos_world", m.foot_pos_world);
  r.array("foot_vel_world", m.foot_vel_world);
  r.array("foot_stance", m.foot_stance);
  r.array("foot_force_world", m.foot_force_world);
  r.array("foot_phase", m.foot_phase);
}

void flatten_fields(const controller_status_t& m, RowBuilder& r) {
  r.field("utime", m.utime);
  r.field("seq", m.seq);
  r.field("mode", m.mode);
  r.field("active_cell", m.active_cell);
  r.field("archive_id", m.archive_id);
  r.field("period_mean_us", m.period_mean_us);
  r.field("period_max_us", m.period_max_us);
  r.field("jitter_p99_us", m.jitter_p99_us);
  r.field("compute_mean_us", m.compute_mean_us);
  r.field("compute_max_us", m.compute_max_us);
  r.field("ticks", m.ticks);
  r.field("overruns", m.overruns);
  r.field("state_age_ms", m.state_age_ms);
  r.field("wbik_residual", m.wbik_residual);
  r.field("wbik_iterations", m.wbik_iterations);
  r.field("faults", m.faults);
  r.field("fault_text", m.fault_text);
  r.field("refusal_text", m.refusal_text);
  r.field("has_heading", m.has_heading);
  r.field("asked_heading_rad", m.asked_heading_rad);
  r.field("walked_heading_rad", m.walked_heading_rad);
  r.field("goal_state", m.goal_state);
  r.field("goal_x", m.goal_x);
  r.field("goal_y", m.goal_y);
  r.field("goal_distance_m", m.goal_distance_m);
  r.field("dropped_undecodable", m.dropped_undecodable);
  r.field("dropped_auth", m.dropped_auth);
  r.field("dropped_invalid", m.dropped_invalid);
  r.field("drop_text", m.drop_text);
}

void flatten_fields(const evolver_progress_t& m, RowBuilder& r) {
  r.field("utime", m.utime);
  r.field("seq", m.seq);
  r.field("gait", m.gait);
  r.field("evaluations", m.evaluations);
  r.field("steps", m.steps);
  r.field("invalid", m.invalid);
  r.field("elapsed_s", m.elapsed_s);
  r.field("time_left_s", m.time_left_s);
  r.field("steps_per_s", m.steps_per_s);
  r.field("episodes_per_s", m.episodes_per_s);
  r.field("coverage", m.coverage);
  r.field("num_cells", m.num_cells);
  r.field("qd_score", m.qd_score);
  r.field("best_fitness", m.best_fitness);
  r.field("best_distance_m", m.best_distance_m);
}

void flatten_fields(const policy_select_t& m, RowBuilder& r) {
  r.field("utime", m.utime);
  r.field("seq", m.seq);
  r.field("command", m.command);
  r.field("by_heading", m.by_heading);
  r.field("cell", m.cell);
  r.field("heading_rad", m.heading_rad);
  r.field("goal_x", m.goal_x);
  r.field("goal_y", m.goal_y);
  r.field("has_goal_yaw", m.has_goal_yaw);
  r.field("goal_yaw", m.goal_yaw);
  flatten_auth(m.auth, r);
}

void flatten_fields(const sim_control_t& m, RowBuilder& r) {
  r.field("utime", m.utime);
  r.field("seq", m.seq);
  r.field("command", m.command);
  r.array("push_force_world", m.push_force_world);
  r.field("push_duration_s", m.push_duration_s);
  r.array("base_pos_world", m.base_pos_world);
  r.array("base_quat_world", m.base_quat_world);
  r.field("num_joints", m.num_joints);
  r.array("q", m.q);
  flatten_auth(m.auth, r);
}

void flatten_fields(const run_info_t& m, RowBuilder& r) {
  r.field("utime", m.utime);
  r.field("seq", m.seq);
  r.field("process", m.process);
  r.field("version", m.version);
  r.field("num_entries", m.num_entries);
  r.array("keys", m.keys);
  r.array("values", m.values);
}

void flatten_fields(const archive_cell_t& m, RowBuilder& r) {
  r.field("filled", m.filled);
  r.field("fitness", m.fitness);
  r.field("heading_rad", m.heading_rad);
  r.field("final_x", m.final_x);
  r.field("final_y", m.final_y);
  r.field("final_yaw", m.final_yaw);
  r.field("num_params", m.num_params);
  r.array("params", m.params);
}

// archive_t: the scalar fields in the main row; each cell a row of the "cells" table, keyed by
// the archive's utime, seq and archive_id and the cell index.
void flatten_archive(const archive_t& m, FlatMessage& out) {
  RowBuilder r(out.row);
  r.field("utime", m.utime);
  r.field("seq", m.seq);
  r.field("archive_id", m.archive_id);
  r.field("robot", m.robot);
  r.field("gait", m.gait);
  r.field("num_inputs", m.num_inputs);
  r.field("num_hidden", m.num_hidden);
  r.field("num_outputs", m.num_outputs);
  r.field("activation", m.activation);
  r.field("seed", m.seed);
  r.field("evaluations", m.evaluations);
  r.field("steps", m.steps);
  r.field("wall_s", m.wall_s);
  r.field("config_text", m.config_text);
  r.field("num_cells", m.num_cells);
  out.sub_table = "cells";
  out.sub_rows.resize(m.cells.size());
  for (size_t i = 0; i < m.cells.size(); ++i) {
    RowBuilder c(out.sub_rows[i]);
    c.field("utime", m.utime);
    c.field("seq", m.seq);
    c.field("archive_id", m.archive_id);
    c.field("cell", static_cast<int32_t>(i));
    flatten_fields(m.cells[i], c);
  }
}

template <class Msg>
bool flatten(std::span<const uint8_t> payload, FlatMessage& out) {
  Msg msg;
  if (!decode_exact(payload, msg)) return false;
  out = FlatMessage{};
  if constexpr (std::is_same_v<Msg, archive_t>) {
    flatten_archive(msg, out);
  } else {
    RowBuilder r(out.row);
    flatten_fields(msg, r);
  }
  return true;
}

template <class Msg>
DecodeStatus check(std::span<const uint8_t> payload) {
  Msg msg;
  return decode_message(payload.data(), payload.size(), msg);
}

template <class Msg>
MessageType entry(bool has_header) {
  return {Msg::getTypeName(), Msg::getHash(), has_header, &flatten<Msg>, &check<Msg>};
}

}  // namespace

const std::vector<MessageType>& message_types() {
  static const std::vector<MessageType> types = {
      entry<robot_state_t>(true),    entry<joint_command_t>(true),
      entry<srbd_reference_t>(true), entry<controller_status_t>(true),
      entry<archive_t>(true),        entry<evolver_progress_t>(true),
      entry<policy_select_t>(true),  entry<sim_control_t>(true),
      entry<run_info_t>(true),       entry<archive_cell_t>(false),
  };
  return types;
}

std::optional<int64_t> read_fingerprint(std::span<const uint8_t> payload) {
  if (payload.size() < 8) return std::nullopt;
  return read_be64(payload.data());
}

const MessageType* find_message_type(std::span<const uint8_t> payload) {
  const auto fp = read_fingerprint(payload);
  if (!fp) return nullptr;
  for (const auto& t : message_types()) {
    if (t.fingerprint == *fp) return &t;
  }
  return nullptr;
}

std::optional<MessageHeader> peek_header(std::span<const uint8_t> payload) {
  if (payload.size() < 24) return std::nullopt;
  const MessageType* t = find_message_type(payload);
  if (!t || !t->has_header) return std::nullopt;
  return MessageHeader{read_be64(payload.data() + 8), read_be64(payload.data() + 16)};
}

}  // namespace evoloco
