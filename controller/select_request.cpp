#include "controller/select_request.h"

#include <cmath>

namespace evoloco {

namespace {
constexpr const char* kModes[] = {"idle", "stand-up", "stand", "walk", "stop", "damp"};
constexpr int kNumModes = 6;
int mode_of(const std::string& name) {
  for (int m = 0; m < kNumModes; ++m)
    if (name == kModes[m]) return m;
  return -1;
}
double wrapped_rad(double deg) {
  return std::remainder(deg * M_PI / 180.0, 2 * M_PI);
}
}  // namespace

const char* controller_mode_name(int mode) {
  return mode >= 0 && mode < kNumModes ? kModes[mode] : "no status";
}

void add_select_options(po::options_description& options) {
  options.add_options()("command", po::value<std::string>(),
                        "stand, walk, goto, stop, damp or reset (default: stand, or none "
                        "with --wait-mode)")("heading", po::value<double>(),
                                             "deg, walk towards this heading (world)")(
      "cell", po::value<int>(), "walk this archive cell")(
      "x", po::value<double>(), "m, goto: goal x in world")("y", po::value<double>(),
                                                            "m, goto: goal y in world")(
      "yaw", po::value<double>(), "deg, goto: final yaw in world (optional)")(
      "repeat", po::value<int>()->default_value(3),
      "send this many times, 20 ms apart (UDP multicast may drop one)")(
      "wait-mode", po::value<std::string>(),
      "wait until CONTROLLER_STATUS reports this mode: idle stand-up stand walk stop damp")(
      "timeout-s", po::value<double>()->default_value(10.0),
      "s, --wait-mode gives up after this (exit status 1)");
}

SelectRequest select_request(const Config& cfg) {
  SelectRequest r;
  const bool wait = cfg.has("wait-mode");
  if (wait) {
    r.wait_mode = mode_of(cfg.get<std::string>("wait-mode"));
    if (r.wait_mode < 0) cfg.fail("wait-mode", "must be idle, stand-up, stand, walk, stop or damp");
  }
  r.timeout_s = cfg.get_in_range<double>("timeout-s", 0.0, 86400.0);
  r.repeat = cfg.get_in_range<int>("repeat", 1, 100);
  const std::string& c = r.command =
      cfg.has("command") ? cfg.get<std::string>("command") : (wait ? "" : "stand");
  policy_select_t& msg = r.msg;
  if (c == "stand")
    msg.command = policy_select_t::COMMAND_STAND;
  else if (c == "walk")
    msg.command = policy_select_t::COMMAND_WALK;
  else if (c == "goto")
    msg.command = policy_select_t::COMMAND_GOTO;
  else if (c == "stop")
    msg.command = policy_select_t::COMMAND_STOP;
  else if (c == "damp")
    msg.command = policy_select_t::COMMAND_DAMP;
  else if (c == "reset")
    r.reset = true;
  else if (!c.empty())
    cfg.fail("command", "must be stand, walk, goto, stop, damp or reset");
  r.what = c;
  if (c == "walk") {
    if (cfg.has("heading") == cfg.has("cell"))
      cfg.fail("command", "walk needs exactly one of --heading or --cell");
    if (cfg.has("heading")) {
      msg.by_heading = true;
      msg.heading_rad = wrapped_rad(cfg.get<double>("heading"));
      r.what += " heading " + std::to_string(cfg.get<double>("heading")) + " deg";
    } else {
      msg.cell = cfg.get_in_range<int>("cell", 0, 1 << 20);
      r.what += " cell " + std::to_string(msg.cell);
    }
  }
  if (c == "goto") {
    if (!cfg.has("x") || !cfg.has("y")) cfg.fail("command", "goto needs --x and --y (m, world)");
    msg.goal_x = cfg.get_in_range<double>("x", -1e6, 1e6);
    msg.goal_y = cfg.get_in_range<double>("y", -1e6, 1e6);
    msg.has_goal_yaw = cfg.has("yaw");
    if (msg.has_goal_yaw) msg.goal_yaw = wrapped_rad(cfg.get<double>("yaw"));
    r.what += " (" + std::to_string(msg.goal_x) + ", " + std::to_string(msg.goal_y) + ")";
  }
  return r;
}

}  // namespace evoloco
