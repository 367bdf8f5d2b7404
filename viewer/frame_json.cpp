#include "viewer/frame_json.h"

#include <cmath>
#include <stdexcept>

namespace evoloco {
namespace {

using nlohmann::json;

double round_to(double v, double step) {
  if (!std::isfinite(v)) return 0.0;  // JSON has no NaN; the page draws 0
  return std::round(v / step) * step;
}
json vec(const double* v, int n, double step) {
  json a = json::array();
  for (int i = 0; i < n; ++i) a.push_back(round_to(v[i], step));
  return a;
}
template <class Rows>
json rows3(const Rows& rows, int n, double step) {
  json a = json::array();
  for (int i = 0; i < n; ++i) a.push_back(vec(&rows[i][0], 3, step));
  return a;
}
template <class Bools>
json bools(const Bools& b, int n) {
  json a = json::array();
  for (int i = 0; i < n; ++i) a.push_back(static_cast<bool>(b[i]));
  return a;
}

constexpr double kLength = 1e-4;  // m
constexpr double kAngle = 1e-4;   // rad, quaternion components
constexpr double kForce = 0.1;    // N

}  // namespace

json state_json(const robot_state_t& s) {
  const int nj = std::min<int>(s.num_joints, static_cast<int>(s.q.size()));
  const int nf = std::min<int>(s.num_feet, static_cast<int>(s.foot_contact.size()));
  return {
      {"t", s.utime * 1e-6},
      {"seq", s.seq},
      {"base",
       {{"p", vec(s.base_pos_world, 3, kLength)}, {"q", vec(s.base_quat_world, 4, kAngle)}}},
      {"j", vec(s.q.data(), nj, kAngle)},
      {"contact", bools(s.foot_contact, nf)},
      {"force", rows3(s.foot_force_world, std::min<int>(nf, s.foot_force_world.size()), kForce)},
      {"flags", s.flags}};
}

json reference_json(const srbd_reference_t& r) {
  const int nf = std::min<int>(r.num_feet, static_cast<int>(r.foot_pos_world.size()));
  return {
      {"t_s", round_to(r.t_s, 1e-4)},
      {"cell", r.cell},
      {"p", vec(r.base_pos_world, 3, kLength)},
      {"q", vec(r.base_quat_world, 4, kAngle)},
      {"feet", rows3(r.foot_pos_world, nf, kLength)},
      {"stance", bools(r.foot_stance, std::min<int>(nf, r.foot_stance.size()))},
      {"force", rows3(r.foot_force_world, std::min<int>(nf, r.foot_force_world.size()), kForce)}};
}

const char* mode_name(int mode) {
  switch (mode) {
    case controller_status_t::MODE_IDLE:
      return "idle";
    case controller_status_t::MODE_STAND_UP:
      return "stand_up";
    case controller_status_t::MODE_STAND:
      return "stand";
    case controller_status_t::MODE_WALK:
      return "walk";
    case controller_status_t::MODE_STOP:
      return "stop";
    case controller_status_t::MODE_DAMP:
      return "damp";
    default:
      return "unknown";
  }
}

json status_json(const controller_status_t& s) {
  json names = json::array();
  if (s.faults & controller_status_t::FAULT_STALE_STATE) names.push_back("stale_state");
  if (s.faults & controller_status_t::FAULT_TILT) names.push_back("tilt");
  if (s.faults & controller_status_t::FAULT_LOW_BASE) names.push_back("low_base");
  if (s.faults & controller_status_t::FAULT_ROBOT) names.push_back("robot");
  return {{"mode", s.mode},     {"mode_name", mode_name(s.mode)},  {"cell", s.active_cell},
          {"faults", s.faults}, {"fault_names", std::move(names)}, {"fault_text", s.fault_text}};
}

json archive_json(const archive_t& a) {
  json cells = json::array();
  int filled = 0;
  for (int i = 0; i < static_cast<int>(a.cells.size()); ++i) {
    const auto& c = a.cells[i];
    if (!c.filled) continue;
    ++filled;
    cells.push_back({{"i", i},
                     {"heading_deg", round_to(c.heading_rad * 180.0 / M_PI, 0.01)},
                     {"x", round_to(c.final_x, 1e-3)},
                     {"y", round_to(c.final_y, 1e-3)},
                     {"distance", round_to(std::hypot(c.final_x, c.final_y), 1e-3)},
                     {"fitness", round_to(c.fitness, 1e-4)}});
  }
  return {{"id", a.archive_id},
          {"gait", a.gait},
          {"num_cells", a.num_cells},
          {"filled", filled},
          {"cells", std::move(cells)}};
}

json FrameBuilder::frame(const robot_state_t& s, bool status_on_change) {
  json f = state_json(s);
  if (reference_) f["ref"] = *reference_;
  if (status_ && (!status_on_change || status_ != last_status_sent_)) {
    f["status"] = *status_;
    last_status_sent_ = status_;
  }
  return f;
}

FrameSampler::FrameSampler(double rate_hz) : period_s_(1.0 / rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) {
    throw std::invalid_argument("FrameSampler: the display rate must be > 0 Hz");
  }
}

bool FrameSampler::take(double t_s) {
  if (!started_ || t_s < last_s_) {
    started_ = true;
    t0_s_ = last_s_ = t_s;
    next_k_ = 1;
    return true;
  }
  last_s_ = t_s;
  // 1e-9 s of slack: utimes are whole microseconds, the grid is not.
  if (t_s + 1e-9 < t0_s_ + static_cast<double>(next_k_) * period_s_) return false;
  next_k_ = static_cast<long long>(std::floor((t_s + 1e-9 - t0_s_) / period_s_)) + 1;
  return true;
}

}  // namespace evoloco
