#pragma once
/// @file
/// Reading LCM's wire format without trusting it: the cursor the generated checks
/// (`evoloco/wire_checks.hpp`, written by gen_wire_checks.py) walk a message with.
/// Nothing here allocates; every count is checked in 64-bit arithmetic against the bytes left.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace evoloco {

/// Why a message was dropped, or kOk. The order is the order of the per-kind counters.
enum class DecodeStatus : uint8_t {
  kOk = 0,
  kForeignFingerprint,  ///< the first 8 bytes are not this type's LCM fingerprint
  kTruncated,           ///< the bytes end before the layout does
  kBadLength,           ///< a length field is negative, zero where it cannot be, or above its max
  kTrailingBytes,       ///< bytes left over after the whole layout
};
inline constexpr int kNumDecodeStatus = 5;

/// Short name of a status, as printed in counters and exit lines.
constexpr const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kForeignFingerprint:
      return "foreign_fingerprint";
    case DecodeStatus::kTruncated:
      return "truncated";
    case DecodeStatus::kBadLength:
      return "bad_length";
    case DecodeStatus::kTrailingBytes:
      return "trailing_bytes";
  }
  return "?";
}

namespace wire {

/// Longest string a message may carry (bytes, with the terminating NUL).
inline constexpr int64_t kMaxStringBytes = 1 << 20;
/// Largest message any evoloco type may be (an archive of many cells fits well inside).
inline constexpr size_t kMaxMessageBytes = size_t{16} << 20;

/// The generated checks specialise this for every LCM type: `walk(reader)` and `kName`.
template <class Msg>
struct WireCheck;

/// A bounds-checked cursor over one message's bytes (big-endian, as LCM writes them).
class WireReader {
 public:
  WireReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  size_t position() const { return pos_; }
  size_t left() const { return size_ - pos_; }
  /// What failed first, e.g. "joint_command_t.num_joints = -1"; "" while nothing has.
  const std::string& detail() const { return detail_; }

  bool i8(int64_t& v) { return integer(1, v); }
  bool i16(int64_t& v) { return integer(2, v); }
  bool i32(int64_t& v) { return integer(4, v); }
  bool i64(int64_t& v) { return integer(8, v); }

  /// True when `count` items of at least `item_bytes` each fit in the bytes left.
  bool fits(uint64_t item_bytes, uint64_t count) const {
    return item_bytes == 0 || count <= left() / item_bytes;
  }
  /// Skips `count` items of `item_bytes`; false (and nothing skipped) when they do not fit.
  bool skip(uint64_t item_bytes, uint64_t count) {
    if (!fits(item_bytes, count)) return false;
    pos_ += static_cast<size_t>(item_bytes * count);
    return true;
  }
  /// One LCM string: int32 length including the NUL, the bytes, the NUL.
  DecodeStatus string(const char* field, int64_t max_bytes) {
    int64_t n = 0;
    if (!i32(n)) return too_long(field);
    if (n < 1 || n > max_bytes) return bad_length(field, n);
    if (!skip(1, static_cast<uint64_t>(n))) return too_long(field);
    // lcm-gen's decoder drops the last byte and its encoder stops at the first NUL: anything
    // else than one NUL at the end would not survive a round trip.
    const auto* text = data_ + pos_ - static_cast<size_t>(n);
    if (text[n - 1] != 0 || std::memchr(text, 0, static_cast<size_t>(n - 1)) != nullptr) {
      return bad_length(field, n);
    }
    return DecodeStatus::kOk;
  }

  DecodeStatus bad_length(const char* field, int64_t value) {
    if (detail_.empty()) detail_ = std::string(field) + " = " + std::to_string(value);
    return DecodeStatus::kBadLength;
  }
  DecodeStatus too_long(const char* field) {
    if (detail_.empty()) detail_ = std::string(field) + ": bytes end first";
    return DecodeStatus::kTruncated;
  }

 private:
  bool integer(int bytes, int64_t& v) {
    if (left() < static_cast<size_t>(bytes)) {
      if (detail_.empty()) detail_ = "bytes end inside a fixed field";
      return false;
    }
    uint64_t u = 0;
    for (int i = 0; i < bytes; ++i) u = (u << 8) | data_[pos_ + i];
    pos_ += static_cast<size_t>(bytes);
    const int shift = 64 - 8 * bytes;  // sign-extend
    v = static_cast<int64_t>(u << shift) >> shift;
    return true;
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  std::string detail_;
};

}  // namespace wire
}  // namespace evoloco
