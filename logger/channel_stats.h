#pragma once
// Per-channel statistics of a message stream (live in the logger, or read back from a log):
// messages, bytes, rate, and gaps in `seq` for channels carrying evoloco types. A gap is a
// jump of seq by more than one: seq - last_seq - 1 messages lost on the way. A seq that does
// not increase (a publisher restarted, or two publishers on one channel) is counted as a reset.
//
//   ChannelStatsTable stats;
//   stats.add("ROBOT_STATE", payload, recv_utime);
//   stats.print(stdout);
#include <array>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <span>
#include <string>

#include "lcmtypes/wire_reader.h"

namespace evoloco {

struct ChannelStats {
  int64_t messages = 0;
  int64_t bytes = 0;        ///< payload bytes
  int64_t first_utime = 0;  ///< us, receive time of the first message
  int64_t last_utime = 0;   ///< us, of the last one
  bool has_seq = false;     ///< an evoloco type with a header was seen
  int64_t last_seq = 0;
  int64_t seq_gaps = 0;    ///< messages missing between consecutive seqs
  int64_t seq_resets = 0;  ///< seq went backwards or repeated
  int64_t dropped = 0;     ///< received but not recorded (logger buffer full)
  /// Payloads that do not decode, by kind (index: DecodeStatus): a fingerprint that is not the
  /// channel's evoloco type, truncated, a bad length, trailing bytes. Recorded all the same.
  std::array<int64_t, kNumDecodeStatus> undecodable{};
  int64_t undecodable_total() const;
  std::string type;  ///< type name, "" when not an evoloco type

  /// Messages per second between the first and the last message (0 for fewer than two).
  double rate_hz() const;
};

class ChannelStatsTable {
 public:
  /// Counts one message; returns the channel's entry.
  ChannelStats& add(const std::string& channel, std::span<const uint8_t> payload,
                    int64_t recv_utime);
  ChannelStats& at(const std::string& channel) { return channels_[channel]; }
  const std::map<std::string, ChannelStats>& channels() const { return channels_; }

  int64_t total_messages() const;
  int64_t total_gaps() const;
  int64_t total_dropped() const;
  int64_t total_undecodable() const;
  /// us between the first and the last message over all channels.
  int64_t duration_us() const;

  /// A table: channel, type, messages, rate, bytes, seq gaps, resets, dropped; then totals.
  void print(std::FILE* out) const;

 private:
  std::map<std::string, ChannelStats> channels_;
};

}  // namespace evoloco
