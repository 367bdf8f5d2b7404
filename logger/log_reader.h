#pragma once
// A strict reader of LCM log files (the format of lcm-logger and lcm::LogFile). Unlike
// lcm::LogFile it never skips bytes to find the next sync word and never aborts on garbage: it
// stops at the first event that is truncated or corrupt and says where.
//
//   LogReader log("run.lcmlog");
//   while (auto ev = log.next()) { use(ev->channel, ev->data); }
//   if (log.error()) std::fprintf(stderr, "%s\n", log.error()->c_str());
//
// Event layout (big-endian): u32 sync 0xEDA1DA01, i64 event number, i64 timestamp (us),
// i32 channel length, i32 data length, channel bytes, data bytes.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace evoloco {

class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LogEventView {
  int64_t eventnum;
  int64_t timestamp_us;  ///< receive time
  std::string channel;
  std::span<const uint8_t> data;  ///< valid until the next call to next()
  int64_t offset;                 ///< byte offset of the event's sync word in the file
};

class LogReader {
 public:
  /// Throws LogError naming the file when it cannot be opened.
  explicit LogReader(std::filesystem::path path);
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;
  ~LogReader();

  /// The next complete event; nullopt at the end of the file or at the first bad event (then
  /// error() says what and where).
  std::optional<LogEventView> next();

  /// "FILE: byte offset N: WHAT" for a truncated or corrupt log; nullopt for a clean end.
  const std::optional<std::string>& error() const { return error_; }
  /// Bytes of the file that hold complete, valid events (the offset where reading stopped).
  int64_t valid_bytes() const { return offset_; }
  int64_t file_size() const { return file_size_; }
  const std::filesystem::path& path() const { return path_; }

  /// Largest event fields accepted; a larger length means a corrupt header.
  static constexpr int32_t kMaxChannelLength = 1024;

 private:
  void fail(int64_t offset, const std::string& what);

  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  int64_t file_size_ = 0;
  int64_t offset_ = 0;
  std::vector<uint8_t> data_;
  std::optional<std::string> error_;
};

inline constexpr uint32_t kLcmLogSync = 0xEDA1DA01u;

}  // namespace evoloco
