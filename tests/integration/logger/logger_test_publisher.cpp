// logger_test_publisher: a real publisher process for the logger's integration tests. Publishes
// a ROBOT_STATE stream (seq 0, 1, ... with chosen jumps, i.e. messages "lost" on purpose), the
// pd_hold command answering each state, and one sample of every project type. With
// --respond_s it is a stand-in controller instead: it answers every ROBOT_STATE it receives.
#include <chrono>
#include <cstdio>
#include <thread>

#include "core/config/config.h"
#include "core/transport/lcm_bus.h"
#include "logger/pd_hold_producer.h"
#include "tests/unit/logger/sample_messages.h"

int main(int argc, char** argv) {
  return evoloco::run_main("logger_test_publisher", [&] {
    using evoloco::po::value;
    evoloco::Config cfg("logger_test_publisher", "publishes test traffic for the logger tests");
    cfg.options().add_options()                                                        //
        ("count", value<int>()->default_value(100), "ROBOT_STATE messages")            //
        ("rate_hz", value<double>()->default_value(1000), "state rate; 0: no pacing")  //
        ("skip", value<std::string>()->default_value(""),
         "pairs 'AT N ...': after the state with seq AT, seq jumps by N extra")                 //
        ("commands", value<bool>()->default_value(true), "publish ROBOT_COMMAND too")           //
        ("samples", value<bool>()->default_value(true), "one message of every type, SAMPLE_*")  //
        ("seed", value<int>()->default_value(1), "seed of the sample values")                   //
        ("big_archive", value<bool>()->default_value(false),
         "also an archive of 180 cells x 150 parameters (~120 KB, fragmented) on BIG_ARCHIVE")  //
        ("respond_s", value<double>()->default_value(0),
         "instead: answer every ROBOT_STATE with its pd_hold command for this long (a stand-in "
         "controller for a lockstep simulator)");
    evoloco::add_bus_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;
    const auto skip = cfg.get_numbers("skip");
    if (skip.size() % 2) cfg.fail("skip", "needs pairs of numbers");
    const int count = cfg.get_in_range<int>("count", 0, 10'000'000);
    const double rate = cfg.get_in_range<double>("rate_hz", 0, 1e6);
    const auto seed = static_cast<uint64_t>(cfg.get<int>("seed"));

    evoloco::LcmBus bus(evoloco::bus_options(cfg));
    const evoloco::PdHoldParams params{
        {0, 0.4, -0.8, 0, 0.4, -0.8, 0, -0.4, 0.8, 0, -0.4, 0.8}, 80, 2};
    if (const double respond_s = cfg.get_in_range<double>("respond_s", 0, 3600); respond_s > 0) {
      int64_t answered = 0;
      auto sub = bus.subscribe<evoloco::robot_state_t>(
          "ROBOT_STATE", [&](const evoloco::robot_state_t& state, int64_t) {
            bus.publish("ROBOT_COMMAND", evoloco::pd_hold_command(state, params));
            ++answered;
          });
      std::printf("responding\n");
      std::fflush(stdout);
      const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(respond_s);
      while (std::chrono::steady_clock::now() < end) bus.handle_timeout_ms(50);
      std::printf("answered %lld states\n", static_cast<long long>(answered));
      return 0;
    }

    const auto start = std::chrono::steady_clock::now();
    int64_t seq = 0;
    for (int i = 0; i < count; ++i) {
      if (rate > 0) {
        std::this_thread::sleep_until(
            start + std::chrono::microseconds(static_cast<int64_t>(i * 1e6 / rate)));
      }
      const auto state = evoloco::testing::make_robot_state(seq, seed);
      bus.publish("ROBOT_STATE", state);
      if (cfg.get<bool>("commands"))
        bus.publish("ROBOT_COMMAND", evoloco::pd_hold_command(state, params));
      for (size_t k = 0; k + 1 < skip.size(); k += 2) {
        if (static_cast<int64_t>(skip[k]) == seq) seq += static_cast<int64_t>(skip[k + 1]);
      }
      ++seq;
    }
    int samples = 0;
    if (cfg.get<bool>("samples")) {
      for (const auto& [channel, bytes] :
           evoloco::testing::encoded_samples(evoloco::testing::make_sample_messages(seed))) {
        // Own channel names: the tools must find the types by fingerprint alone.
        bus.publish_raw("SAMPLE_" + channel, bytes.data(), bytes.size());
        ++samples;
      }
    }
    if (cfg.get<bool>("big_archive")) {
      auto archive = evoloco::testing::make_sample_messages(seed).archive;
      archive.archive_id = "big";
      archive.cells.resize(180, archive.cells.front());
      archive.num_cells = 180;
      for (size_t c = 0; c < archive.cells.size(); ++c) {
        archive.cells[c].num_params = 150;
        archive.cells[c].params.resize(150);
        for (size_t k = 0; k < 150; ++k)
          archive.cells[c].params[k] = static_cast<float>(c * 1000 + k);
      }
      bus.publish("BIG_ARCHIVE", archive);
    }
    std::printf("published %d states, last seq %lld, %d samples\n", count,
                static_cast<long long>(seq - 1), samples);
    return 0;
  });
}
