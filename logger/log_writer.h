#pragma once
// Writes standard LCM log files (lcm::LogFile) with rotation by size: DIR/NAME-000.lcmlog,
// DIR/NAME-001.lcmlog, ... Every file starts with the run description (EVOLOCO_RUN_INFO).
// Nothing reaches the file before flush() (a 1 MiB stdio buffer), so after a crash the file
// holds every event up to the last flush, possibly followed by one partial event.
#include <lcm/lcm-cpp.hpp>

#include <evoloco/run_info_t.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace evoloco {

struct LogWriterOptions {
  std::filesystem::path dir;
  std::string name = "evoloco";  // file name stem
  int64_t rotate_bytes = 0;      ///< start a new file before exceeding this size; 0: never
  bool fsync = false;            ///< fsync on every flush (survives power loss, costs latency)
};

class LogWriter {
 public:
  /// Creates the directory if needed and opens the first file. Throws std::runtime_error naming
  /// the file when it exists already or cannot be written.
  LogWriter(LogWriterOptions options, run_info_t run_info);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  void write(const std::string& channel, std::span<const uint8_t> data, int64_t utime);
  /// Replaces the run description: written now into the current file and at the start of
  /// every later file.
  void update_run_info(const run_info_t& run_info);
  void flush();

  const std::vector<std::filesystem::path>& files() const { return files_; }
  int64_t events_written() const { return events_; }
  int64_t bytes_written() const { return total_bytes_; }

  static std::filesystem::path file_path(const LogWriterOptions& options, int index);

 private:
  void open_next();
  void write_event(const std::string& channel, std::span<const uint8_t> data, int64_t utime);
  void write_run_info();

  LogWriterOptions options_;
  run_info_t run_info_;
  std::unique_ptr<lcm::LogFile> file_;
  std::vector<std::filesystem::path> files_;
  std::vector<uint8_t> run_info_bytes_;
  int64_t file_bytes_ = 0;
  int64_t file_events_ = 0;
  int64_t events_ = 0;
  int64_t total_bytes_ = 0;
};

}  // namespace evoloco
