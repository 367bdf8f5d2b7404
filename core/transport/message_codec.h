#pragma once
/// @file
/// The one way bytes from outside become an evoloco LCM message: in every process, in the log
/// tools and in the archive loader.
///
///   robot_state_t state;
///   if (decode_message(rb.data, rb.data_size, state) != DecodeStatus::kOk) { count, drop }
///
/// The generated walk (`evoloco/wire_checks.hpp`, from the .lcm files) checks the fingerprint
/// and every length field against its maximum and the bytes left before lcm-gen's decoder,
/// which trusts them, runs; so a crafted length never allocates and never throws.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "evoloco/wire_checks.hpp"
#include "lcmtypes/wire_reader.h"

namespace evoloco {

/// Checks `data` as one complete encoded `Msg` (fingerprint first) and decodes it into `out`.
/// On anything but kOk, `out` is left in an unspecified but valid state. Never throws.
/// `detail`, when given, receives what failed ("joint_command_t.num_joints = -1").
template <class Msg>
DecodeStatus decode_message(const void* data, size_t size, Msg& out,
                            std::string* detail = nullptr) noexcept;

/// The first 8 bytes as LCM's big-endian fingerprint (0 when fewer than 8).
uint64_t read_fingerprint(const void* data, size_t size) noexcept;

/// Per-kind counts of dropped messages (index: DecodeStatus; kOk counts decoded ones).
struct DecodeCounts {
  std::array<int64_t, kNumDecodeStatus> by_status{};
  int64_t& operator[](DecodeStatus s) { return by_status[static_cast<size_t>(s)]; }
  int64_t operator[](DecodeStatus s) const { return by_status[static_cast<size_t>(s)]; }
  /// All dropped messages (every status but kOk).
  int64_t dropped() const;
  /// "truncated 3, bad_length 2" (only the non-zero drop kinds), "none" when there are none.
  std::string text() const;
};

// ---------------------------------------------------------------------------------------------

template <class Msg>
DecodeStatus decode_message(const void* data, size_t size, Msg& out, std::string* detail) noexcept {
  try {
    if (size < 8) {
      if (detail) *detail = "shorter than an LCM fingerprint";
      return DecodeStatus::kTruncated;
    }
    if (read_fingerprint(data, size) != static_cast<uint64_t>(Msg::getHash())) {
      if (detail) *detail = std::string("not a ") + wire::WireCheck<Msg>::kName;
      return DecodeStatus::kForeignFingerprint;
    }
    if (size > wire::kMaxMessageBytes) {
      if (detail) *detail = "larger than any evoloco message may be";
      return DecodeStatus::kBadLength;
    }
    wire::WireReader reader(static_cast<const uint8_t*>(data) + 8, size - 8);
    if (const DecodeStatus s = wire::WireCheck<Msg>::walk(reader); s != DecodeStatus::kOk) {
      if (detail) *detail = reader.detail();
      return s;
    }
    if (reader.left() != 0) {
      if (detail) *detail = std::to_string(reader.left()) + " bytes after the message";
      return DecodeStatus::kTrailingBytes;
    }
    // The layout is known to fit: lcm-gen's decoder reads exactly these bytes.
    if (out.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size)) {
      if (detail) *detail = "lcm-gen's decoder disagreed with the wire check";
      return DecodeStatus::kBadLength;
    }
    return DecodeStatus::kOk;
  } catch (...) {  // std::bad_alloc in a vector's resize: out of memory, not a bad message
    if (detail) *detail = "out of memory while decoding";
    return DecodeStatus::kBadLength;
  }
}

}  // namespace evoloco
