#include "logger/log_reader.h"

#include <cerrno>
#include <cstring>

namespace evoloco {

namespace {
uint64_t be(const uint8_t* p, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}
}  // namespace

LogReader::LogReader(std::filesystem::path path) : path_(std::move(path)) {
  file_ = std::fopen(path_.c_str(), "rb");
  if (!file_) {
    throw LogError("cannot open log '" + path_.string() + "': " + std::strerror(errno));
  }
  std::error_code ec;
  file_size_ = static_cast<int64_t>(std::filesystem::file_size(path_, ec));
  if (ec) file_size_ = 0;
}

LogReader::~LogReader() {
  if (file_) std::fclose(file_);
}

void LogReader::fail(int64_t offset, const std::string& what) {
  error_ = path_.string() + ": byte offset " + std::to_string(offset) + ": " + what;
}

std::optional<LogEventView> LogReader::next() {
  if (error_) return std::nullopt;
  constexpr size_t kHeader = 4 + 8 + 8 + 4 + 4;
  uint8_t h[kHeader];
  const size_t got = std::fread(h, 1, kHeader, file_);
  if (got == 0 && std::feof(file_)) return std::nullopt;  // clean end
  if (got < kHeader) {
    fail(offset_, "truncated event header (" + std::to_string(got) + " of " +
                      std::to_string(kHeader) + " bytes)");
    return std::nullopt;
  }
  const uint32_t sync = static_cast<uint32_t>(be(h, 4));
  if (sync != kLcmLogSync) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "bad sync word 0x%08x (expected 0x%08x)", sync, kLcmLogSync);
    fail(offset_, buf);
    return std::nullopt;
  }
  LogEventView ev;
  ev.offset = offset_;
  ev.eventnum = static_cast<int64_t>(be(h + 4, 8));
  ev.timestamp_us = static_cast<int64_t>(be(h + 12, 8));
  const auto channel_len = static_cast<int32_t>(be(h + 20, 4));
  const auto data_len = static_cast<int32_t>(be(h + 24, 4));
  if (channel_len <= 0 || channel_len > kMaxChannelLength) {
    fail(offset_, "corrupt event header: channel length " + std::to_string(channel_len));
    return std::nullopt;
  }
  if (data_len < 0) {
    fail(offset_, "corrupt event header: data length " + std::to_string(data_len));
    return std::nullopt;
  }
  const int64_t body = int64_t{channel_len} + data_len;
  const int64_t end = offset_ + static_cast<int64_t>(kHeader) + body;
  if (end > file_size_) {
    std::error_code ec;  // the file may have grown since it was opened (a live log)
    const auto now = std::filesystem::file_size(path_, ec);
    if (!ec) file_size_ = static_cast<int64_t>(now);
  }
  if (end > file_size_) {
    fail(offset_, "truncated event (needs " + std::to_string(end - offset_) + " bytes, " +
                      std::to_string(file_size_ - offset_) + " left in the file)");
    return std::nullopt;
  }
  ev.channel.resize(static_cast<size_t>(channel_len));
  data_.resize(static_cast<size_t>(data_len));
  if (std::fread(ev.channel.data(), 1, ev.channel.size(), file_) != ev.channel.size() ||
      std::fread(data_.data(), 1, data_.size(), file_) != data_.size()) {
    fail(offset_, "truncated event body");
    return std::nullopt;
  }
  for (const char c : ev.channel) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      fail(offset_, "corrupt event: control character in the channel name");
      return std::nullopt;
    }
  }
  ev.data = std::span<const uint8_t>(data_.data(), data_.size());
  offset_ = end;
  return ev;
}

}  // namespace evoloco
