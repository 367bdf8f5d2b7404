// Test peer: answers every policy_select_t on PING_<suffix> with the same message on PONG.
// Exits after --count messages or on SIGTERM.
#include <evoloco/policy_select_t.hpp>

#include <csignal>

#include "core/transport/lcm_bus.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
}

int main(int argc, char** argv) {
  return evoloco::run_main("lcm_echo_peer", [&] {
    evoloco::Config cfg("lcm_echo_peer", "answers PING with PONG over LCM (test helper)");
    evoloco::add_bus_options(cfg.options());
    cfg.options().add_options()("count", evoloco::po::value<int>()->default_value(-1),
                                "exit after answering this many messages (-1: never)");
    if (!cfg.parse(argc, argv)) return 0;
    std::signal(SIGTERM, [](int) { g_stop = 1; });
    evoloco::LcmBus bus(evoloco::bus_options(cfg));
    const int count = cfg.get<int>("count");
    int answered = 0;
    auto sub = bus.subscribe<evoloco::policy_select_t>(
        "PING", [&](const evoloco::policy_select_t& m, int64_t) {
          bus.publish("PONG", m);
          ++answered;
        });
    while (!g_stop && (count < 0 || answered < count)) bus.handle_timeout_ms(50);
    return 0;
  });
}
