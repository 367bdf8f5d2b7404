#include "logger/recorder_options.h"

#include <cstdlib>
#include <cstring>
#include <ctime>
#include <sstream>

#include "core/robot/robot_model.h"
#include "logger/run_info.h"

namespace evoloco {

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
BusOptions with_socket_buffer(BusOptions bus, int bytes) {
  if (bus.url.empty()) {
    const char* env = std::getenv("LCM_DEFAULT_URL");
    bus.url = env && *env ? env : kDefaultLcmUrl;
  }
  if (bytes > 0 && bus.url.rfind("udpm://", 0) == 0 &&
      bus.url.find("recv_buf_size") == std::string::npos) {
    bus.url += (bus.url.find('?') == std::string::npos ? "?" : "&");
    bus.url += "recv_buf_size=" + std::to_string(bytes);
  }
  return bus;
}

void add_recorder_options(po::options_description& options) {
  using po::value;
  options.add_options()                                                             //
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
}

RecorderOptions recorder_options(const Config& cfg) {
  RecorderOptions options{
      .filter = ChannelFilter(cfg.get<std::string>("channels.include"),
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
  return options;
}

run_info_t recorder_run_info(const Config& cfg, int argc, const char* const* argv) {
  run_info_t info = make_run_info("evoloco-logger", argc, argv);
  set_entry(info, "config:evoloco-logger", cfg.effective_text());
  std::istringstream configs(cfg.get<std::string>("run.configs"));
  for (std::string file; configs >> file;) {
    add_config_file(info, resolve_project_path(file));
  }
  if (const auto robot_file = cfg.get<std::string>("run.robot"); !robot_file.empty()) {
    const auto path = resolve_project_path(cfg.get_path("run.robot"));
    const auto robot = RobotModel::load(path);
    set_entry(info, "robot", robot.name());
    add_config_file(info, path);
  }
  return info;
}

void print_recorder_report(const Recorder& recorder, int signal_number, std::FILE* out) {
  std::fprintf(out, "evoloco-logger: stopped (%s); %lld messages written to %zu file(s):\n",
               signal_number               ? strsignal(signal_number)
               : !recorder.error().empty() ? "write error"
                                           : "duration reached",
               static_cast<long long>(recorder.written()), recorder.files().size());
  for (const auto& f : recorder.files()) std::fprintf(out, "  %s\n", f.c_str());
  recorder.stats().print(out);
  if (recorder.dropped() > 0) {
    std::fprintf(out,
                 "warning: %lld messages dropped because the buffer was full (disk too slow; "
                 "raise buffer.slots)\n",
                 static_cast<long long>(recorder.dropped()));
  }
  std::fflush(out);
}

}  // namespace evoloco
