#include "tools/mission/mission.h"

#include <evoloco/controller_status_t.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace evoloco {

namespace {
constexpr double kPi = 3.14159265358979323846;
double wrap_deg(double a) {
  return std::remainder(a, 360.0);
}
double dir_deg(double dx, double dy) {
  return std::atan2(dy, dx) * 180 / kPi;
}

double number(const std::string& word, const std::string& step, const char* what) {
  try {
    size_t used = 0;
    const double v = std::stod(word, &used);
    if (used != word.size() || !std::isfinite(v)) throw std::invalid_argument(word);
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument("plan step '" + step + "': " + what + " '" + word +
                                "' is not a number");
  }
}
}  // namespace

std::vector<PlanStep> parse_plan(const std::string& plan) {
  std::vector<PlanStep> steps;
  std::stringstream all(plan);
  std::string part;
  while (std::getline(all, part, ';')) {
    std::istringstream words(part);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.empty()) continue;
    std::string text;
    for (const auto& x : w) text += (text.empty() ? "" : " ") + x;
    PlanStep s;
    s.text = text;
    if (w[0] == "walk") {
      if (w.size() != 3)
        throw std::invalid_argument("plan step '" + text + "': walk HEADING_DEG SECONDS");
      s.kind = PlanStep::Kind::walk;
      s.heading_deg = number(w[1], text, "heading");
      s.duration_s = number(w[2], text, "duration");
      if (s.duration_s <= 0 || s.duration_s > 3600)
        throw std::invalid_argument("plan step '" + text + "': duration must be in (0, 3600] s");
    } else if (w[0] == "goto") {
      if (w.size() != 3 && w.size() != 4)
        throw std::invalid_argument("plan step '" + text + "': goto X Y [YAW_DEG]");
      s.kind = PlanStep::Kind::go_to;
      s.x = number(w[1], text, "x");
      s.y = number(w[2], text, "y");
      if (w.size() == 4) s.yaw_deg = number(w[3], text, "yaw");
    } else if (w[0] == "stop") {
      if (w.size() != 1)
        throw std::invalid_argument("plan step '" + text + "': stop takes nothing");
      s.kind = PlanStep::Kind::stop;
    } else {
      throw std::invalid_argument("plan step '" + text + "': unknown command '" + w[0] +
                                  "' (walk, goto, stop)");
    }
    steps.push_back(s);
  }
  if (steps.empty()) throw std::invalid_argument("the plan has no step");
  return steps;
}

std::optional<double> worst_window_error_deg(const std::vector<PathPoint>& path, double asked_deg,
                                             double from_s, double to_s, double window_s,
                                             double step_s) {
  std::optional<double> worst;
  if (path.empty()) return worst;
  size_t i = 0;
  for (double t = from_s; t + window_s <= to_s + 1e-9; t += step_s) {
    while (i + 1 < path.size() && path[i].t_s < t - 1e-9) ++i;
    size_t j = i;
    while (j + 1 < path.size() && path[j].t_s < t + window_s - 1e-9) ++j;
    const double dx = path[j].x - path[i].x, dy = path[j].y - path[i].y;
    const double e =
        std::hypot(dx, dy) < 1e-6 ? 180.0 : std::abs(wrap_deg(dir_deg(dx, dy) - asked_deg));
    worst = std::max(worst.value_or(0.0), e);
  }
  return worst;
}

namespace {
policy_select_t select(int8_t command) {
  policy_select_t m{};
  m.command = command;
  m.cell = -1;
  return m;
}

// Runs until pred() or timeout (robot time); false on a robot error.
template <class Pred>
bool run_until(MissionRobot& robot, double timeout_s, double dt, Pred pred) {
  const double until = robot.time_s() + timeout_s;
  while (!pred()) {
    if (robot.time_s() >= until) return true;
    if (!robot.advance(dt)) return false;
  }
  return true;
}

bool stand_up(MissionRobot& robot, double dt) {
  robot.request(select(policy_select_t::COMMAND_STAND));
  return run_until(robot, 10.0, dt,
                   [&] { return robot.mode() == controller_status_t::MODE_STAND; }) &&
         robot.mode() == controller_status_t::MODE_STAND;
}
}  // namespace

MissionResult run_mission(MissionRobot& robot, const std::vector<PlanStep>& plan,
                          const MissionOptions& o) {
  MissionResult result;
  const double dt = o.sample_s;
  if (!stand_up(robot, dt)) {
    throw std::runtime_error("the robot did not stand up: " + robot.status_text() +
                             (robot.error_text.empty() ? "" : " " + robot.error_text));
  }
  run_until(robot, 0.5, dt, [] { return false; });  // settle in the stance
  // A robot may latch its fall flag until a reset: only a flag that appears counts (the
  // controller faults on it, so DAMP says it too).
  bool latched = robot.fallen();
  bool down = false;
  for (size_t k = 0; k < plan.size(); ++k) {
    const PlanStep& step = plan[k];
    SegmentResult seg;
    seg.command = step.text;
    const double t0 = robot.time_s();
    const Eigen::Vector3d p0 = robot.trunk_world();
    const size_t first_point = result.path.size();
    const auto record = [&] {
      const Eigen::Vector3d p = robot.trunk_world();
      result.path.push_back({robot.time_s() - t0, p.x(), p.y(), static_cast<int>(k)});
      if ((robot.fallen() && !latched) || robot.mode() == controller_status_t::MODE_DAMP)
        down = true;
    };
    record();
    policy_select_t m{};
    bool ok = true;
    if (step.kind == PlanStep::Kind::walk) {
      m = select(policy_select_t::COMMAND_WALK);
      m.by_heading = true;
      m.heading_rad = std::remainder(step.heading_deg * kPi / 180, 2 * kPi);
      seg.asked_heading_deg = wrap_deg(step.heading_deg);
      robot.request(m);
      while (ok && !down && robot.time_s() - t0 < step.duration_s - 1e-9) {
        ok = robot.advance(dt);
        record();
      }
    } else if (step.kind == PlanStep::Kind::go_to) {
      m = select(policy_select_t::COMMAND_GOTO);
      m.goal_x = step.x;
      m.goal_y = step.y;
      m.has_goal_yaw = step.yaw_deg.has_value();
      m.goal_yaw = step.yaw_deg ? std::remainder(*step.yaw_deg * kPi / 180, 2 * kPi) : 0.0;
      seg.asked_heading_deg = dir_deg(step.x - p0.x(), step.y - p0.y());
      result.goals.emplace_back(step.x, step.y);
      robot.request(m);
      // Until the controller has settled the goto (reached or unreachable) and stands.
      bool started = false;
      while (ok && !down && robot.time_s() - t0 < o.goto_timeout_s) {
        ok = robot.advance(dt);
        record();
        const int8_t g = robot.goal_state();
        if (g == controller_status_t::GOAL_ACTIVE) started = true;
        if ((started || robot.time_s() - t0 > 1.0) && g != controller_status_t::GOAL_ACTIVE &&
            robot.mode() == controller_status_t::MODE_STAND)
          break;
      }
      const Eigen::Vector3d p = robot.trunk_world();
      result.goal_error_m = std::hypot(p.x() - step.x, p.y() - step.y);
      const double yaw = robot.trunk_yaw_rad();
      seg.final_yaw_deg = yaw * 180 / kPi;
      if (step.yaw_deg) {
        seg.goal_yaw_error_deg =
            std::abs(std::remainder(yaw - *step.yaw_deg * kPi / 180, 2 * kPi)) * 180 / kPi;
      }
      const int8_t g = robot.goal_state();
      seg.note = g == controller_status_t::GOAL_REACHED       ? "reached"
                 : g == controller_status_t::GOAL_UNREACHABLE ? robot.status_text()
                 : g == controller_status_t::GOAL_ACTIVE      ? "timed out"
                                                              : robot.status_text();
    } else {
      robot.request(select(policy_select_t::COMMAND_STOP));
      while (ok && !down && robot.time_s() - t0 < 10.0) {
        ok = robot.advance(dt);
        record();
        if (robot.mode() == controller_status_t::MODE_STAND && robot.time_s() - t0 > 0.1) break;
      }
    }
    if (!ok) throw std::runtime_error("the robot went away: " + robot.error_text);
    const Eigen::Vector3d p1 = robot.trunk_world();
    seg.duration_s = robot.time_s() - t0;
    seg.fell = down;
    // Walked heading: the displacement after the first second (the turn-in), else the whole.
    const std::vector<PathPoint> pts(result.path.begin() + first_point, result.path.end());
    Eigen::Vector2d from(p0.x(), p0.y());
    for (const auto& q : pts) {
      if (q.t_s >= o.skip_s && seg.duration_s > o.skip_s + 0.5) {
        from = {q.x, q.y};
        break;
      }
    }
    seg.distance_m = std::hypot(p1.x() - p0.x(), p1.y() - p0.y());
    if (step.kind != PlanStep::Kind::stop &&
        std::hypot(p1.x() - from.x(), p1.y() - from.y()) > 1e-3)
      seg.walked_heading_deg = dir_deg(p1.x() - from.x(), p1.y() - from.y());
    if (step.kind == PlanStep::Kind::walk && !down) {
      seg.worst_window_error_deg =
          worst_window_error_deg(pts, *seg.asked_heading_deg, o.skip_s, seg.duration_s, o.window_s);
    } else if (step.kind == PlanStep::Kind::go_to && !down) {
      // Windows towards the goal from where each starts, while still 0.5 m away at its end.
      std::optional<double> worst;
      size_t i = 0;
      for (double t = o.skip_s; t + o.window_s <= seg.duration_s + 1e-9; t += 0.1) {
        while (i + 1 < pts.size() && pts[i].t_s < t - 1e-9) ++i;
        size_t j = i;
        while (j + 1 < pts.size() && pts[j].t_s < t + o.window_s - 1e-9) ++j;
        if (std::hypot(step.x - pts[j].x, step.y - pts[j].y) < 0.5) break;
        const double want = dir_deg(step.x - pts[i].x, step.y - pts[i].y);
        const double e =
            std::abs(wrap_deg(dir_deg(pts[j].x - pts[i].x, pts[j].y - pts[i].y) - want));
        worst = std::max(worst.value_or(0.0), e);
      }
      seg.worst_window_error_deg = worst;
    }
    if (down) seg.note = "fell: " + robot.status_text();
    if (o.progress) {
      std::fprintf(stderr,
                   "evoloco-mission: [%zu/%zu] %-16s %5.1f s  %5.2f m  asked %7s  walked %7s  "
                   "worst 2 s window %6s%s%s\n",
                   k + 1, plan.size(), step.text.c_str(), seg.duration_s, seg.distance_m,
                   seg.asked_heading_deg
                       ? (std::to_string(std::lround(*seg.asked_heading_deg)) + " deg").c_str()
                       : "-",
                   seg.walked_heading_deg
                       ? (std::to_string(std::lround(*seg.walked_heading_deg)) + " deg").c_str()
                       : "-",
                   seg.worst_window_error_deg
                       ? (std::to_string(std::lround(*seg.worst_window_error_deg)) + " deg").c_str()
                       : "-",
                   seg.note.empty() ? "" : "  ", seg.note.c_str());
    }
    result.segments.push_back(seg);
    if (down) {
      result.fell = true;
      if (!o.reset_on_fall) break;
      if (!robot.reset()) {
        std::fprintf(stderr, "evoloco-mission: this robot cannot be reset: the plan ends here\n");
        break;
      }
      down = false;
      latched = robot.fallen();
      run_until(robot, 0.5, dt, [] { return false; });
      if (!stand_up(robot, dt)) {
        std::fprintf(stderr, "evoloco-mission: no stand after the reset (%s): the plan ends here\n",
                     robot.status_text().c_str());
        break;
      }
    }
  }
  if (robot.mode() == controller_status_t::MODE_WALK) {
    robot.request(select(policy_select_t::COMMAND_STOP));
    run_until(robot, 5.0, dt, [&] { return robot.mode() != controller_status_t::MODE_WALK; });
  }
  return result;
}

namespace {
nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string svg(const MissionResult& r, const std::string& title) {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  for (const auto& p : r.path) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  for (const auto& g : r.goals) {
    x0 = std::min(x0, g.x()), x1 = std::max(x1, g.x()), y0 = std::min(y0, g.y()),
    y1 = std::max(y1, g.y());
  }
  const double pad = 0.5, span = std::max({x1 - x0, y1 - y0, 1.0}) + 2 * pad;
  const double size = 640, scale = (size - 80) / span;
  const auto X = [&](double x) { return 40 + (x - x0 + pad) * scale; };
  const auto Y = [&](double y) { return 60 + (y1 + pad - y) * scale; };
  static const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                 "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(1);
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << size << "' height='"
    << size + 20 + 14.0 * static_cast<double>(r.segments.size())
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n"
    << "<text x='10' y='20' font-size='14'>" << title << "</text>\n";
  // 1 m grid
  for (double g = std::floor(x0 - pad); g <= x1 + pad; g += 1)
    o << "<line x1='" << X(g) << "' y1='" << Y(y0 - pad) << "' x2='" << X(g) << "' y2='"
      << Y(y1 + pad) << "' stroke='#eee'/>\n";
  for (double g = std::floor(y0 - pad); g <= y1 + pad; g += 1)
    o << "<line x1='" << X(x0 - pad) << "' y1='" << Y(g) << "' x2='" << X(x1 + pad) << "' y2='"
      << Y(g) << "' stroke='#eee'/>\n";
  for (size_t k = 0; k < r.segments.size(); ++k) {
    const char* c = colors[k % 8];
    o << "<polyline fill='none' stroke='" << c << "' stroke-width='2' points='";
    const PathPoint* first = nullptr;
    int n = 0;
    for (const auto& p : r.path) {
      if (p.segment != static_cast<int>(k)) continue;
      if (!first) first = &p;
      if (n++ % 5 == 0) o << X(p.x) << ',' << Y(p.y) << ' ';  // 20 Hz is enough to draw
    }
    o << "'/>\n";
    const auto& s = r.segments[k];
    if (first && s.asked_heading_deg) {  // the asked heading: a dashed arrow from the start
      const double a = *s.asked_heading_deg * kPi / 180, L = 0.6;
      o << "<line x1='" << X(first->x) << "' y1='" << Y(first->y) << "' x2='"
        << X(first->x + L * std::cos(a)) << "' y2='" << Y(first->y + L * std::sin(a))
        << "' stroke='" << c << "' stroke-dasharray='4 3' stroke-width='1.5'/>\n";
    }
    o << "<text x='10' y='" << size + 14.0 * static_cast<double>(k + 1) << "' fill='" << c << "'>"
      << s.command << (s.fell ? " (fell)" : "") << "</text>\n";
  }
  for (const auto& g : r.goals)
    o << "<circle cx='" << X(g.x()) << "' cy='" << Y(g.y()) << "' r='" << 0.25 * scale
      << "' fill='none' stroke='black' stroke-dasharray='3 3'/>\n";
  if (!r.path.empty())
    o << "<circle cx='" << X(r.path.front().x) << "' cy='" << Y(r.path.front().y)
      << "' r='4' fill='black'/>\n";
  o << "<text x='" << size - 200 << "' y='20'>grid 1 m; dashed: asked heading</text>\n</svg>\n";
  return o.str();
}
}  // namespace

void write_mission(const std::string& dir, const MissionResult& r, const std::string& plan,
                   const std::string& archive_id, const std::string& mode) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  nlohmann::json j;
  j["fell"] = r.fell;
  j["goal_error_m"] = opt(r.goal_error_m);
  j["plan"] = plan;
  j["archive_id"] = archive_id;
  j["mode"] = mode;
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : r.segments) {
    segs.push_back({{"command", s.command},
                    {"asked_heading_deg", opt(s.asked_heading_deg)},
                    {"walked_heading_deg", opt(s.walked_heading_deg)},
                    {"worst_window_error_deg", opt(s.worst_window_error_deg)},
                    {"distance_m", s.distance_m},
                    {"duration_s", s.duration_s},
                    {"fell", s.fell},
                    {"note", s.note}});
    if (s.final_yaw_deg) {
      segs.back()["final_yaw_deg"] = *s.final_yaw_deg;
      segs.back()["goal_yaw_error_deg"] = opt(s.goal_yaw_error_deg);
    }
  }
  j["segments"] = segs;
  const fs::path json = fs::path(dir) / "mission.json";
  {
    std::ofstream f(json.string() + ".tmp");
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + json.string());
  }
  fs::rename(json.string() + ".tmp", json);
  std::ofstream f(fs::path(dir) / "mission.svg");
  f << svg(r, "evoloco-mission: " + plan);
  {
    std::ofstream csv(fs::path(dir) / "path.csv");
    csv << "segment,t_s,x,y\n";
    for (const auto& p : r.path)
      csv << p.segment << ',' << p.t_s << ',' << p.x << ',' << p.y << '\n';
  }
}

}  // namespace evoloco
