#include "logger/log_writer.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/transport/lcm_bus.h"
#include "logger/run_info.h"

namespace evoloco {

namespace fs = std::filesystem;

namespace {
constexpr int64_t kEventHeaderBytes = 4 + 8 + 8 + 4 + 4;
constexpr size_t kStdioBuffer = 1 << 20;
}  // namespace

fs::path LogWriter::file_path(const LogWriterOptions& options, int index) {
  char num[16];
  std::snprintf(num, sizeof num, "-%03d", index);
  return options.dir / (options.name + num + ".lcmlog");
}

LogWriter::LogWriter(LogWriterOptions options, run_info_t run_info)
    : options_(std::move(options)), run_info_(std::move(run_info)) {
  std::error_code ec;
  fs::create_directories(options_.dir, ec);
  if (ec) {
    throw std::runtime_error("cannot create log directory '" + options_.dir.string() +
                             "': " + ec.message());
  }
  open_next();
}

LogWriter::~LogWriter() {
  try {
    if (file_) flush();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evoloco logger: %s\n", e.what());  // destructors must not throw
  }
}

void LogWriter::open_next() {
  if (file_) flush();
  const fs::path path = file_path(options_, static_cast<int>(files_.size()));
  if (fs::exists(path)) {
    throw std::runtime_error("log file '" + path.string() +
                             "' exists already (choose another --out or log.name)");
  }
  file_ = std::make_unique<lcm::LogFile>(path.string(), "w");
  if (!file_->good()) {
    throw std::runtime_error("cannot write log file '" + path.string() +
                             "': " + std::strerror(errno));
  }
  std::setvbuf(file_->getFilePtr(), nullptr, _IOFBF, kStdioBuffer);
  files_.push_back(path);
  file_bytes_ = 0;
  file_events_ = 0;
  write_run_info();
}

void LogWriter::write_run_info() {
  run_info_.utime = wall_utime();
  run_info_bytes_.resize(static_cast<size_t>(run_info_.getEncodedSize()));
  run_info_.encode(run_info_bytes_.data(), 0, static_cast<int>(run_info_bytes_.size()));
  write_event(kRunInfoChannel, run_info_bytes_, run_info_.utime);
  ++run_info_.seq;
}

void LogWriter::update_run_info(const run_info_t& run_info) {
  const int64_t seq = run_info_.seq;
  run_info_ = run_info;
  run_info_.seq = seq;
  write_run_info();
}

void LogWriter::write(const std::string& channel, std::span<const uint8_t> data, int64_t utime) {
  const int64_t size = kEventHeaderBytes + static_cast<int64_t>(channel.size() + data.size());
  if (options_.rotate_bytes > 0 && file_events_ > 1 && file_bytes_ + size > options_.rotate_bytes) {
    open_next();
  }
  write_event(channel, data, utime);
}

void LogWriter::write_event(const std::string& channel, std::span<const uint8_t> data,
                            int64_t utime) {
  lcm::LogEvent ev;
  ev.eventnum = file_events_;
  ev.timestamp = utime;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(data.size());
  ev.data = const_cast<uint8_t*>(data.data());  // LogFile's API is not const-correct
  if (file_->writeEvent(&ev) != 0) {
    throw std::runtime_error("write to log file '" + files_.back().string() +
                             "' failed: " + std::strerror(errno));
  }
  const int64_t size = kEventHeaderBytes + static_cast<int64_t>(channel.size() + data.size());
  file_bytes_ += size;
  total_bytes_ += size;
  ++file_events_;
  ++events_;
}

void LogWriter::flush() {
  std::FILE* f = file_->getFilePtr();
  if (std::fflush(f) != 0) {
    throw std::runtime_error("flush of log file '" + files_.back().string() +
                             "' failed: " + std::strerror(errno));
  }
  if (options_.fsync) ::fsync(fileno(f));
}

}  // namespace evoloco
