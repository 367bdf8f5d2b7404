// evoloco-spray: sprays the stack's channels with hostile LCM traffic (random, truncated,
// bad-length, NaN, replayed, reordered, bit-flipped and forged messages) to check that a robot
// process, a driver or the controller survives it and counts it (docs/lcm-interface.md).
#include <csignal>
#include <cstdio>
#include <sstream>

#include "core/config/config.h"
#include "tools/hostile/hostile_traffic.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;

std::vector<std::string> words(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string w; std::getline(in, w, ',');) {
    if (!w.empty()) out.push_back(w);
  }
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-spray", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-spray",
                        "sprays the stack's LCM channels with hostile messages built from the "
                        "real traffic it hears; prints what it sent per channel and kind");
    evoloco::add_bus_options(cfg.options());
    cfg.options().add_options()("channels",
                                po::value<std::string>()->default_value(
                                    "ROBOT_COMMAND,ROBOT_STATE,POLICY_SELECT,SIM_CONTROL"),
                                "comma-separated channels to spray")(
        "kinds",
        po::value<std::string>()->default_value(
            "random,truncated,bad_length,nan,replayed,reordered,bit_flipped,forged"),
        "comma-separated kinds of hostile message")(
        "rate", po::value<double>()->default_value(2000), "hostile messages per second, in all")(
        "duration-s", po::value<double>()->default_value(10),
        "s; rate x duration messages are sent (a late sender catches up)")(
        "warmup-s", po::value<double>()->default_value(0.5),
        "s of listening first, to capture real messages to mutate")(
        "seed", po::value<uint64_t>()->default_value(1), "seed of every random choice");
    if (!cfg.parse(argc, argv)) return 0;
    evoloco::SprayOptions o;
    o.channels = words(cfg.get<std::string>("channels"));
    o.kinds.clear();
    for (const auto& w : words(cfg.get<std::string>("kinds"))) {
      try {
        o.kinds.push_back(evoloco::hostile_kind_from_string(w));
      } catch (const std::invalid_argument& e) {
        cfg.fail("kinds", e.what());
      }
    }
    o.rate_hz = cfg.get_in_range<double>("rate", 1, 1e6);
    o.duration_s = cfg.get_in_range<double>("duration-s", 0, 1e6);
    o.seed = cfg.get<uint64_t>("seed");
    evoloco::BusOptions bus_opts = evoloco::bus_options(cfg);
    bus_opts.key_file.clear();  // an attacker has no key
    evoloco::LcmBus bus(bus_opts);
    evoloco::HostileSprayer sprayer(bus, o);
    std::signal(SIGINT, [](int) { g_stop = 1; });
    std::signal(SIGTERM, [](int) { g_stop = 1; });
    const double warmup_s = cfg.get_in_range<double>("warmup-s", 0, 60);
    for (int ms = 0; ms < warmup_s * 1000 && !g_stop; ms += 10) bus.handle_timeout_ms(10);
    std::fprintf(stderr, "evoloco-spray: %lld messages at %.0f Hz on %s\n",
                 static_cast<long long>(o.rate_hz * o.duration_s), o.rate_hz, bus.url().c_str());
    const evoloco::SprayReport r = sprayer.run(g_stop);
    std::printf("%s", r.table().c_str());
    for (const auto& [channel, counts] : r.sent) {
      std::printf("sent %s %lld\n", channel.c_str(), static_cast<long long>(r.sent_on(channel)));
    }
    std::printf(
        "evoloco-spray: %lld hostile messages in %.2f s (%.0f Hz), built from %lld real "
        "ones\n",
        static_cast<long long>(r.total), r.wall_s, r.wall_s > 0 ? r.total / r.wall_s : 0.0,
        static_cast<long long>(r.real_messages_seen));
    return 0;
  });
}
