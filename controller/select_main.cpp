// evoloco-select: tells the controller what to do (POLICY_SELECT): stand, walk (by heading or
// cell), goto, stop, damp; reset puts the simulated robot back in its nominal stance
// (SIM_CONTROL); --wait-mode waits until CONTROLLER_STATUS reports a mode (for scripts).
#include <evoloco/controller_status_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/sim_control_t.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

#include "controller/select_request.h"
#include "core/transport/lcm_bus.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-select", [&] {
    evoloco::Config cfg("evoloco-select",
                        "publishes POLICY_SELECT: evoloco-select --command walk --heading 45 "
                        "(degrees, world; 0 = +x), --cell N, --command goto --x X --y Y [--yaw "
                        "DEG], --command stand|stop|damp; --command reset (SIM_CONTROL: the "
                        "simulated robot back in its nominal stance); --wait-mode MODE waits for "
                        "CONTROLLER_STATUS to report it (after the command, if any)");
    evoloco::add_bus_options(cfg.options());
    evoloco::add_select_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;
    evoloco::SelectRequest req = evoloco::select_request(cfg);

    evoloco::LcmBus bus(evoloco::bus_options(cfg));
    int8_t mode = -1;
    std::string refusal;
    auto sub = bus.subscribe<evoloco::controller_status_t>(
        "CONTROLLER_STATUS", [&](const evoloco::controller_status_t& s, int64_t) {
          mode = s.mode;
          refusal = s.refusal_text;
        });
    for (int i = 0; i < req.repeat && !req.command.empty(); ++i) {
      if (req.reset) {
        evoloco::sim_control_t r{};
        r.command = evoloco::sim_control_t::COMMAND_RESET;
        r.seq = i;
        r.utime = evoloco::wall_utime();
        bus.publish("SIM_CONTROL", r);
      } else {
        req.msg.seq = i;  // each invocation is a new publisher: its seq starts at 0
        req.msg.utime = evoloco::wall_utime();
        bus.publish("POLICY_SELECT", req.msg);
      }
      if (i + 1 < req.repeat) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!req.command.empty()) {
      std::printf("evoloco-select: %s sent on %s\n", req.what.c_str(),
                  bus.channel(req.reset ? "SIM_CONTROL" : "POLICY_SELECT").c_str());
    }
    if (req.wait_mode < 0) return 0;
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(req.timeout_s);
    while (mode != req.wait_mode && std::chrono::steady_clock::now() < until)
      bus.handle_timeout_ms(20);
    if (mode == req.wait_mode) {
      std::printf("evoloco-select: mode %s\n", evoloco::controller_mode_name(req.wait_mode));
      return 0;
    }
    std::fprintf(stderr, "evoloco-select: no mode %s within %.1f s (last: %s%s%s)\n",
                 evoloco::controller_mode_name(req.wait_mode), req.timeout_s,
                 evoloco::controller_mode_name(mode),
                 refusal.empty() ? "" : "; refused: ", refusal.c_str());
    return 1;
  });
}
