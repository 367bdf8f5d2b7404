#pragma once
/// @file
/// Hostile traffic for the stack's own channels: what an attacker or a broken network can put
/// on the LCM group. `evoloco-spray` sends it; the hostile-traffic test checks that every
/// process survives and counts all of it.
///
/// Mutations start from real messages captured on the channel (or a well-formed template of
/// the channel's type when none has been seen) and are drawn from a seeded stream.
#include <array>
#include <csignal>
#include <cstdint>
#include <deque>
#include <map>
#include <random>
#include <string>
#include <unordered_set>
#include <vector>

#include "core/transport/lcm_bus.h"

namespace evoloco {

/// What one hostile message is.
enum class HostileKind : uint8_t {
  kRandom = 0,  ///< random bytes of random length
  kTruncated,   ///< a real message cut short
  kBadLength,   ///< a real message with its first length field -1 or 2^31-1 (sometimes cut there)
  kNan,         ///< a real message with NaN in a value, re-encoded (its MAC, if any, kept)
  kReplayed,    ///< a real message seen 50 to 200 messages ago, sent again unchanged
  kReordered,   ///< a real message one to five messages old, sent again unchanged
  kBitFlipped,  ///< a real message with one to four bits flipped
  kForged,      ///< well-formed and unauthenticated: a limp command with a huge seq, a damp
                ///< select, a simulator reset, a state reporting a fall
};
inline constexpr int kNumHostileKinds = 8;
const char* to_string(HostileKind k);
/// Parses "random", "bad_length", ...; throws std::invalid_argument naming the bad word.
HostileKind hostile_kind_from_string(const std::string& name);
std::vector<HostileKind> all_hostile_kinds();

/// The channels the sprayer knows the type of.
bool is_sprayable_channel(const std::string& base_channel);

/// Makes one hostile message of `kind` for `base_channel` from the recent real messages on it
/// (oldest first; may be empty). Pure: the same rng state gives the same bytes.
std::vector<uint8_t> make_hostile(HostileKind kind, const std::string& base_channel,
                                  const std::deque<std::vector<uint8_t>>& recent,
                                  std::mt19937_64& rng);

struct SprayOptions {
  std::vector<std::string> channels = {"ROBOT_COMMAND", "ROBOT_STATE", "POLICY_SELECT",
                                       "SIM_CONTROL"};
  std::vector<HostileKind> kinds = all_hostile_kinds();
  double rate_hz = 2000;   ///< hostile messages per second over all channels
  double duration_s = 10;  ///< the count sent is rate_hz * duration_s, whatever the load
  uint64_t seed = 1;
};

struct SprayReport {
  /// Messages sent per channel and kind.
  std::map<std::string, std::array<int64_t, kNumHostileKinds>> sent;
  int64_t total = 0;
  double wall_s = 0;
  int64_t real_messages_seen = 0;
  int64_t sent_on(const std::string& channel) const;
  /// A table: channel, then one column per kind.
  std::string table() const;
};

/// Captures real traffic and sprays hostile variants of it, paced to rate_hz. A late sender
/// catches up (the count is fixed), so a loaded machine changes the timing, not the traffic.
class HostileSprayer {
 public:
  HostileSprayer(LcmBus& bus, SprayOptions options);
  SprayReport run(const volatile std::sig_atomic_t& stop);

 private:
  void capture(const std::string& base_channel, const lcm::ReceiveBuffer& rb);

  LcmBus& bus_;
  SprayOptions options_;
  std::mt19937_64 rng_;
  std::map<std::string, std::deque<std::vector<uint8_t>>> recent_;
  std::unordered_set<uint64_t> own_;  // hashes of what we sent: never captured as real
  std::vector<LcmBus::Subscription> subs_;
  int64_t real_seen_ = 0;
};

}  // namespace evoloco
