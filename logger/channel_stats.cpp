#include "logger/channel_stats.h"

#include <algorithm>
#include <limits>

#include "logger/message_types.h"

namespace evoloco {

double ChannelStats::rate_hz() const {
  if (messages < 2 || last_utime <= first_utime) return 0.0;
  // In double: hostile receive times may be far enough apart to overflow int64.
  return static_cast<double>(messages - 1) * 1e6 /
         (static_cast<double>(last_utime) - static_cast<double>(first_utime));
}

ChannelStats& ChannelStatsTable::add(const std::string& channel, std::span<const uint8_t> payload,
                                     int64_t recv_utime) {
  ChannelStats& s = channels_[channel];
  if (s.messages == 0) s.first_utime = recv_utime;
  ++s.messages;
  s.bytes += static_cast<int64_t>(payload.size());
  s.last_utime = recv_utime;
  // A channel carries the evoloco type it first carried; other payloads on it are counted.
  const MessageType* t = find_message_type(payload);
  if (t && s.type.empty()) s.type = t->name;
  if (t) {
    if (const DecodeStatus st = t->check(payload); st != DecodeStatus::kOk) {
      ++s.undecodable[static_cast<size_t>(st)];
      return s;  // its seq means nothing
    }
  } else if (!s.type.empty()) {
    ++s.undecodable[static_cast<size_t>(payload.size() < 8 ? DecodeStatus::kTruncated
                                                           : DecodeStatus::kForeignFingerprint)];
    return s;
  }
  if (const auto h = peek_header(payload)) {
    if (s.has_seq) {
      if (h->seq > s.last_seq) {
        // A hostile or corrupt seq may be anywhere in int64: the difference is taken unsigned
        // (exact for seq > last_seq) and the count saturates instead of overflowing.
        const uint64_t gap = static_cast<uint64_t>(h->seq) - static_cast<uint64_t>(s.last_seq) - 1;
        const uint64_t room =
            static_cast<uint64_t>(std::numeric_limits<int64_t>::max() - s.seq_gaps);
        s.seq_gaps += static_cast<int64_t>(std::min(gap, room));
      } else {
        ++s.seq_resets;
      }
    }
    s.has_seq = true;
    s.last_seq = h->seq;
  }
  return s;
}

int64_t ChannelStatsTable::total_messages() const {
  int64_t n = 0;
  for (const auto& [_, s] : channels_) n += s.messages;
  return n;
}

int64_t ChannelStatsTable::total_gaps() const {
  int64_t n = 0;  // saturating, as each channel's count
  for (const auto& [_, s] : channels_)
    n += std::min(s.seq_gaps, std::numeric_limits<int64_t>::max() - n);
  return n;
}

int64_t ChannelStatsTable::total_dropped() const {
  int64_t n = 0;
  for (const auto& [_, s] : channels_) n += s.dropped;
  return n;
}

int64_t ChannelStats::undecodable_total() const {
  int64_t n = 0;
  for (const int64_t k : undecodable) n += k;
  return n;
}

int64_t ChannelStatsTable::total_undecodable() const {
  int64_t n = 0;
  for (const auto& [_, s] : channels_) n += s.undecodable_total();
  return n;
}

int64_t ChannelStatsTable::duration_us() const {
  int64_t first = std::numeric_limits<int64_t>::max();
  int64_t last = std::numeric_limits<int64_t>::min();
  for (const auto& [_, s] : channels_) {
    if (s.messages == 0) continue;
    first = std::min(first, s.first_utime);
    last = std::max(last, s.last_utime);
  }
  if (last < first) return 0;
  // Saturates: hostile receive times may lie further apart than int64 holds.
  const uint64_t span = static_cast<uint64_t>(last) - static_cast<uint64_t>(first);
  return static_cast<int64_t>(
      std::min(span, static_cast<uint64_t>(std::numeric_limits<int64_t>::max())));
}

void ChannelStatsTable::print(std::FILE* out) const {
  std::fprintf(out, "%-28s %-30s %9s %10s %12s %8s %6s %8s %11s\n", "channel", "type", "messages",
               "rate_hz", "bytes", "seq_gaps", "resets", "dropped", "undecodable");
  int64_t bytes = 0;
  for (const auto& [name, s] : channels_) {
    const std::string gaps = s.has_seq ? std::to_string(s.seq_gaps) : "-";
    const std::string resets = s.has_seq ? std::to_string(s.seq_resets) : "-";
    std::fprintf(out, "%-28s %-30s %9lld %10.1f %12lld %8s %6s %8lld %11lld\n", name.c_str(),
                 s.type.empty() ? "?" : s.type.c_str(), static_cast<long long>(s.messages),
                 s.rate_hz(), static_cast<long long>(s.bytes), gaps.c_str(), resets.c_str(),
                 static_cast<long long>(s.dropped), static_cast<long long>(s.undecodable_total()));
    bytes += s.bytes;
  }
  for (const auto& [name, s] : channels_) {
    if (s.undecodable_total() == 0) continue;
    std::fprintf(out, "  %s undecodable:", name.c_str());
    for (size_t k = 1; k < s.undecodable.size(); ++k) {
      if (s.undecodable[k]) {
        std::fprintf(out, " %s %lld", to_string(static_cast<DecodeStatus>(k)),
                     static_cast<long long>(s.undecodable[k]));
      }
    }
    std::fprintf(out, "\n");
  }
  std::fprintf(out,
               "total: %zu channels, %lld messages, %lld bytes, %.3f s, %lld seq gaps, "
               "%lld dropped, %lld undecodable\n",
               channels_.size(), static_cast<long long>(total_messages()),
               static_cast<long long>(bytes), static_cast<double>(duration_us()) * 1e-6,
               static_cast<long long>(total_gaps()), static_cast<long long>(total_dropped()),
               static_cast<long long>(total_undecodable()));
}

}  // namespace evoloco
