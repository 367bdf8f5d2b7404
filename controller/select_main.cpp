// evoloco-select: tells the controller what to do (POLICY_SELECT): stand, walk (by heading or
// cell), stop, damp.
#include <evoloco/policy_select_t.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "core/transport/lcm_bus.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-select", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-select",
                        "publishes POLICY_SELECT: evoloco-select --command walk --heading 45 "
                        "(degrees, world; 0 = +x), --cell N, or --command stand|stop|damp");
    evoloco::add_bus_options(cfg.options());
    cfg.options().add_options()("command", po::value<std::string>()->default_value("stand"),
                                "stand, walk, stop or damp")(
        "heading", po::value<double>(), "deg, walk towards this heading (nearest filled cell)")(
        "cell", po::value<int>(), "walk this archive cell")(
        "repeat", po::value<int>()->default_value(3),
        "send this many times, 20 ms apart (UDP multicast may drop one)");
    if (!cfg.parse(argc, argv)) return 0;
    evoloco::policy_select_t msg{};
    const std::string c = cfg.get<std::string>("command");
    if (c == "stand")
      msg.command = evoloco::policy_select_t::COMMAND_STAND;
    else if (c == "walk")
      msg.command = evoloco::policy_select_t::COMMAND_WALK;
    else if (c == "stop")
      msg.command = evoloco::policy_select_t::COMMAND_STOP;
    else if (c == "damp")
      msg.command = evoloco::policy_select_t::COMMAND_DAMP;
    else
      cfg.fail("command", "must be stand, walk, stop or damp");
    if (msg.command == evoloco::policy_select_t::COMMAND_WALK) {
      if (cfg.has("heading") == cfg.has("cell"))
        cfg.fail("command", "walk needs exactly one of --heading or --cell");
      if (cfg.has("heading")) {
        msg.by_heading = true;
        msg.heading_rad = std::remainder(cfg.get<double>("heading") * M_PI / 180.0, 2 * M_PI);
      } else {
        msg.cell = cfg.get_in_range<int>("cell", 0, 1 << 20);
      }
    }
    evoloco::LcmBus bus(evoloco::bus_options(cfg));
    const int repeat = cfg.get_in_range<int>("repeat", 1, 100);
    for (int i = 0; i < repeat; ++i) {
      msg.seq = i;  // each invocation is a new publisher: its seq starts at 0
      msg.utime = evoloco::wall_utime();
      bus.publish("POLICY_SELECT", msg);
      if (i + 1 < repeat) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::printf(
        "evoloco-select: %s%s sent on %s\n", c.c_str(),
        msg.command == evoloco::policy_select_t::COMMAND_WALK
            ? (msg.by_heading
                   ? (" heading " + std::to_string(cfg.get<double>("heading")) + " deg").c_str()
                   : (" cell " + std::to_string(msg.cell)).c_str())
            : "",
        bus.channel("POLICY_SELECT").c_str());
    return 0;
  });
}
