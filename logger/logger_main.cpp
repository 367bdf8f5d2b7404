// evoloco-logger: records LCM channels into standard LCM log files (lcm-logplayer and lcm-spy
// read them) until SIGINT/SIGTERM, then prints per-channel statistics.
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>

#include "core/config/config.h"
#include "core/robot/robot_model.h"
#include "core/transport/lcm_bus.h"
#include "logger/recorder.h"
#include "logger/run_info.h"

namespace {

std::string expand_time(const std::string& pattern) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[256];
  const size_t n = std::strftime(buf, sizeof buf, pattern.c_str(), &tm);
  return n ? std::string(buf, n) : pattern;
}

// The logger must not lose what the bus delivers while it waits for a CPU: give a udpm socket
// a large receive buffer unless the URL chooses one.
evoloco::BusOptions with_socket_buffer(evoloco::BusOptions bus, int bytes) {
  if (bus.url.empty()) {
    const char* env = std::getenv("LCM_DEFAULT_URL");
    bus.url = env && *env ? env : evoloco::kDefaultLcmUrl;
  }
  if (bytes > 0 && bus.url.rfind("udpm://", 0) == 0 &&
      bus.url.find("recv_buf_size") == std::string::npos) {
    bus.url += (bus.url.find('?') == std::string::npos ? "?" : "&");
    bus.url += "recv_buf_size=" + std::to_string(bytes);
  }
  return bus;
}

}  // namespace

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-logger", [&] {
    using evoloco::po::value;
    evoloco::Config cfg("evoloco-logger",
                        "records LCM channels into LCM log files; on SIGINT/SIGTERM flushes and "
                        "prints per-channel statistics (messages, rate, bytes, seq gaps, dropped)",
                        "config/logger.ini");
    cfg.options().add_options()                                                       //
        ("out", value<std::string>(), "output directory (overrides log.dir)")         //
        ("log.dir", value<std::string>()->default_value("logs"), "output directory")  //
        ("log.name", value<std::string>()->default_value("evoloco-%Y%m%d-%H%M%S"),
         "file name stem (strftime codes); files are STEM-NNN.lcmlog")                          //
        ("log.rotate_mb", value<double>()->default_value(256), "MiB per file; 0: no rotation")  //
        ("log.flush_ms", value<int>()->default_value(100), "ms between flushes")                //
        ("log.fsync", value<bool>()->default_value(false), "fsync on every flush")              //
        ("channels.include", value<std::string>()->default_value(".*"),
         "channel regex to record")                                                              //
        ("channels.exclude", value<std::string>()->default_value(""), "channel regex to skip")   //
        ("buffer.slots", value<int>()->default_value(8192), "messages the ring buffers")         //
        ("buffer.slot_bytes", value<int>()->default_value(4096), "bytes preallocated per slot")  //
        ("buffer.socket_bytes", value<int>()->default_value(4 << 20),
         "UDP receive buffer asked for a udpm URL without recv_buf_size (the kernel caps it at "
         "net.core.rmem_max); absorbs bursts while the logger is not scheduled; 0: LCM default")  //
        ("run.configs", value<std::string>()->default_value(""),
         "config files recorded in the run info (space-separated)")  //
        ("run.robot", value<std::string>()->default_value("config/robots/anymal.ini"),
         "robot description recorded in the run info; empty: none")  //
        ("run.duration_s", value<double>()->default_value(0), "stop after this long; 0: on signal");
    evoloco::add_bus_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;

    evoloco::RecorderOptions options{
        .filter = evoloco::ChannelFilter(cfg.get<std::string>("channels.include"),
                                         cfg.get<std::string>("channels.exclude")),
        .ring_slots = static_cast<size_t>(cfg.get_in_range<int>("buffer.slots", 1, 1 << 22)),
        .slot_bytes = static_cast<size_t>(cfg.get_in_range<int>("buffer.slot_bytes", 0, 1 << 24)),
        .flush_ms = cfg.get_in_range<int>("log.flush_ms", 1, 60000),
        .writer = {}};
    options.writer.dir = cfg.has("out") ? std::filesystem::path(cfg.get<std::string>("out"))
                                        : std::filesystem::path(cfg.get<std::string>("log.dir"));
    options.writer.name = expand_time(cfg.get<std::string>("log.name"));
    options.writer.rotate_bytes =
        static_cast<int64_t>(cfg.get_in_range<double>("log.rotate_mb", 0, 1e6) * 1024 * 1024);
    options.writer.fsync = cfg.get<bool>("log.fsync");
    const double duration_s = cfg.get_in_range<double>("run.duration_s", 0, 1e9);

    evoloco::run_info_t info = evoloco::make_run_info("evoloco-logger", argc, argv);
    evoloco::set_entry(info, "config:evoloco-logger", cfg.effective_text());
    std::istringstream configs(cfg.get<std::string>("run.configs"));
    for (std::string file; configs >> file;) {
      evoloco::add_config_file(info, evoloco::resolve_project_path(file));
    }
    if (const auto robot_file = cfg.get<std::string>("run.robot"); !robot_file.empty()) {
      const auto path = evoloco::resolve_project_path(cfg.get_path("run.robot"));
      const auto robot = evoloco::RobotModel::load(path);
      evoloco::set_entry(info, "robot", robot.name());
      evoloco::add_config_file(info, path);
    }

    // Signals are taken by sigtimedwait below; block them before any thread starts.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    evoloco::LcmBus bus(with_socket_buffer(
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
    std::printf("evoloco-logger: stopped (%s); %lld messages written to %zu file(s):\n",
                signal_number               ? strsignal(signal_number)
                : !recorder.error().empty() ? "write error"
                                            : "duration reached",
                static_cast<long long>(recorder.written()), recorder.files().size());
    for (const auto& f : recorder.files()) std::printf("  %s\n", f.c_str());
    recorder.stats().print(stdout);
    if (recorder.dropped() > 0) {
      std::printf(
          "warning: %lld messages dropped because the buffer was full (disk too slow; "
          "raise buffer.slots)\n",
          static_cast<long long>(recorder.dropped()));
    }
    std::fflush(stdout);
    if (const std::string error = recorder.error(); !error.empty()) {
      std::fprintf(stderr, "evoloco-logger: error: %s\n", error.c_str());
      return 2;
    }
    return 0;
  });
}
