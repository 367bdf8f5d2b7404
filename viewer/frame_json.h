#pragma once
// Bus messages as the page's JSON frames. A frame is one robot state with the newest SRBD
// reference and controller status seen before it:
//
// {"t": s (robot clock), "seq", "base": {"p": [m], "q": [w, x, y, z]}, "j": [rad, robot order],
//  "contact": [bool per foot], "force": [[N] per foot, world], "flags",
//  "ref": {"t_s", "cell", "p", "q", "feet": [[m]], "stance": [bool], "force": [[N]]},   (or absent)
//  "status": {"mode", "mode_name", "cell", "faults", "fault_names": [...], "fault_text"}} (or
//  absent)
//
// Values are rounded (0.1 mm, 1e-4 rad, 0.1 N): the page draws them, it does not compute.
#include <evoloco/archive_t.hpp>
#include <evoloco/controller_status_t.hpp>
#include <evoloco/robot_state_t.hpp>
#include <evoloco/srbd_reference_t.hpp>
#include <nlohmann/json.hpp>

#include <optional>

namespace evoloco {

nlohmann::json state_json(const robot_state_t& s);
nlohmann::json reference_json(const srbd_reference_t& r);
nlohmann::json status_json(const controller_status_t& s);
/// "stand_up", "walk", ... for a controller_status_t mode; "unknown" otherwise.
const char* mode_name(int mode);

/// The archive map: {"id", "gait", "num_cells", "filled", "cells": [{"i", "heading_deg",
/// "x", "y", "distance", "fitness"}]} with only the filled cells.
nlohmann::json archive_json(const archive_t& a);

/// Builds frames from a stream of messages: keeps the newest reference and status.
class FrameBuilder {
 public:
  void on_reference(const srbd_reference_t& r) { reference_ = reference_json(r); }
  void on_status(const controller_status_t& s) { status_ = status_json(s); }
  /// The frame of state s. With status_on_change, "status" is left out when it equals the one
  /// of the previous frame built (replays: the page carries it forward).
  nlohmann::json frame(const robot_state_t& s, bool status_on_change = false);

 private:
  std::optional<nlohmann::json> reference_;
  std::optional<nlohmann::json> status_;
  std::optional<nlohmann::json> last_status_sent_;
};

/// Decides which states become frames at a display rate: the first state, then the first state
/// at or after each following period boundary (t0 + k / rate_hz). A state earlier than the one
/// before (a simulator reset) starts the grid again.
class FrameSampler {
 public:
  explicit FrameSampler(double rate_hz);
  bool take(double t_s);

 private:
  double period_s_;
  bool started_ = false;
  double t0_s_ = 0;
  double last_s_ = 0;
  long long next_k_ = 0;
};

}  // namespace evoloco
