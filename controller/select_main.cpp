// evoloco-select: tells the controller what to do (POLICY_SELECT): stand, walk (by heading or
// cell), goto, stop, damp; reset puts the simulated robot back in its nominal stance
// (SIM_CONTROL); --wait-mode waits until CONTROLLER_STATUS reports a mode (for scripts).
#include <evoloco/controller_status_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/sim_control_t.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "core/transport/lcm_bus.h"

namespace {
constexpr const char* kModes[] = {"idle", "stand-up", "stand", "walk", "stop", "damp"};
int mode_of(const std::string& name) {
  for (int m = 0; m < 6; ++m)
    if (name == kModes[m]) return m;
  return -1;
}
}  // namespace

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-select", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-select",
                        "publishes POLICY_SELECT: evoloco-select --command walk --heading 45 "
                        "(degrees, world; 0 = +x), --cell N, --command goto --x X --y Y [--yaw "
                        "DEG], --command stand|stop|damp; --command reset (SIM_CONTROL: the "
                        "simulated robot back in its nominal stance); --wait-mode MODE waits for "
                        "CONTROLLER_STATUS to report it (after the command, if any)");
    evoloco::add_bus_options(cfg.options());
    cfg.options().add_options()("command", po::value<std::string>(),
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
    if (!cfg.parse(argc, argv)) return 0;
    const bool wait = cfg.has("wait-mode");
    const int wait_mode = wait ? mode_of(cfg.get<std::string>("wait-mode")) : -1;
    if (wait && wait_mode < 0)
      cfg.fail("wait-mode", "must be idle, stand-up, stand, walk, stop or damp");
    const std::string c =
        cfg.has("command") ? cfg.get<std::string>("command") : (wait ? "" : "stand");
    evoloco::policy_select_t msg{};
    bool reset = false;
    if (c == "stand")
      msg.command = evoloco::policy_select_t::COMMAND_STAND;
    else if (c == "walk")
      msg.command = evoloco::policy_select_t::COMMAND_WALK;
    else if (c == "goto")
      msg.command = evoloco::policy_select_t::COMMAND_GOTO;
    else if (c == "stop")
      msg.command = evoloco::policy_select_t::COMMAND_STOP;
    else if (c == "damp")
      msg.command = evoloco::policy_select_t::COMMAND_DAMP;
    else if (c == "reset")
      reset = true;
    else if (!c.empty())
      cfg.fail("command", "must be stand, walk, goto, stop, damp or reset");
    if (msg.command == evoloco::policy_select_t::COMMAND_WALK && c == "walk") {
      if (cfg.has("heading") == cfg.has("cell"))
        cfg.fail("command", "walk needs exactly one of --heading or --cell");
      if (cfg.has("heading")) {
        msg.by_heading = true;
        msg.heading_rad = std::remainder(cfg.get<double>("heading") * M_PI / 180.0, 2 * M_PI);
      } else {
        msg.cell = cfg.get_in_range<int>("cell", 0, 1 << 20);
      }
    }
    if (c == "goto") {
      if (!cfg.has("x") || !cfg.has("y")) cfg.fail("command", "goto needs --x and --y (m, world)");
      msg.goal_x = cfg.get_in_range<double>("x", -1e6, 1e6);
      msg.goal_y = cfg.get_in_range<double>("y", -1e6, 1e6);
      msg.has_goal_yaw = cfg.has("yaw");
      if (msg.has_goal_yaw)
        msg.goal_yaw = std::remainder(cfg.get<double>("yaw") * M_PI / 180.0, 2 * M_PI);
    }
    evoloco::LcmBus bus(evoloco::bus_options(cfg));
    int8_t mode = -1;
    std::string refusal;
    auto sub = bus.subscribe<evoloco::controller_status_t>(
        "CONTROLLER_STATUS", [&](const evoloco::controller_status_t& s, int64_t) {
          mode = s.mode;
          refusal = s.refusal_text;
        });
    const int repeat = cfg.get_in_range<int>("repeat", 1, 100);
    for (int i = 0; i < repeat && !c.empty(); ++i) {
      if (reset) {
        evoloco::sim_control_t r{};
        r.command = evoloco::sim_control_t::COMMAND_RESET;
        r.seq = i;
        r.utime = evoloco::wall_utime();
        bus.publish("SIM_CONTROL", r);
      } else {
        msg.seq = i;  // each invocation is a new publisher: its seq starts at 0
        msg.utime = evoloco::wall_utime();
        bus.publish("POLICY_SELECT", msg);
      }
      if (i + 1 < repeat) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!c.empty()) {
      std::string what = c;
      if (c == "walk")
        what += msg.by_heading ? " heading " + std::to_string(cfg.get<double>("heading")) + " deg"
                               : " cell " + std::to_string(msg.cell);
      if (c == "goto")
        what += " (" + std::to_string(msg.goal_x) + ", " + std::to_string(msg.goal_y) + ")";
      std::printf("evoloco-select: %s sent on %s\n", what.c_str(),
                  bus.channel(reset ? "SIM_CONTROL" : "POLICY_SELECT").c_str());
    }
    if (!wait) return 0;
    const double timeout_s = cfg.get_in_range<double>("timeout-s", 0.0, 86400.0);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (mode != wait_mode && std::chrono::steady_clock::now() < until) bus.handle_timeout_ms(20);
    if (mode == wait_mode) {
      std::printf("evoloco-select: mode %s\n", kModes[wait_mode]);
      return 0;
    }
    std::fprintf(stderr, "evoloco-select: no mode %s within %.1f s (last: %s%s%s)\n",
                 kModes[wait_mode], timeout_s, mode >= 0 && mode < 6 ? kModes[mode] : "no status",
                 refusal.empty() ? "" : "; refused: ", refusal.c_str());
    return 1;
  });
}
