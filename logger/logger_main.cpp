// evoloco-logger: records LCM channels into standard LCM log files (lcm-logplayer and lcm-spy
// read them) until SIGINT/SIGTERM, then prints per-channel statistics.
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/config/config.h"
#include "core/transport/lcm_bus.h"
#include "logger/recorder.h"
#include "logger/recorder_options.h"
#include "logger/run_info.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-logger", [&] {
    evoloco::Config cfg("evoloco-logger",
                        "records LCM channels into LCM log files; on SIGINT/SIGTERM flushes and "
                        "prints per-channel statistics (messages, rate, bytes, seq gaps, dropped)",
                        "config/logger.ini");
    evoloco::add_recorder_options(cfg.options());
    evoloco::add_bus_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;

    const evoloco::RecorderOptions options = evoloco::recorder_options(cfg);
    const double duration_s = cfg.get_in_range<double>("run.duration_s", 0, 1e9);

    evoloco::run_info_t info = evoloco::recorder_run_info(cfg, argc, argv);

    // Signals are taken by sigtimedwait below; block them before any thread starts.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    evoloco::LcmBus bus(evoloco::with_socket_buffer(
        evoloco::bus_options(cfg), cfg.get_in_range<int>("buffer.socket_bytes", 0, 1 << 30)));
    evoloco::set_entry(info, "lcm.url", bus.url());
    evoloco::Recorder recorder(options, info);
    recorder.start(bus.lcm());
    std::fprintf(stderr, "evoloco-logger: recording %s from %s into %s\n",
                 options.filter.include().c_str(), bus.url().c_str(),
                 recorder.files().front().c_str());

    const auto start = std::chrono::steady_clock::now();
    int signal_number = 0;
    while (true) {
      const timespec wait{0, 200'000'000};
      const int s = sigtimedwait(&signals, nullptr, &wait);
      if (s > 0) {
        signal_number = s;
        break;
      }
      if (!recorder.error().empty()) break;
      const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
      if (duration_s > 0 && elapsed.count() >= duration_s) break;
    }
    recorder.stop();
    evoloco::print_recorder_report(recorder, signal_number, stdout);
    if (const std::string error = recorder.error(); !error.empty()) {
      std::fprintf(stderr, "evoloco-logger: error: %s\n", error.c_str());
      return 2;
    }
    return 0;
  });
}
