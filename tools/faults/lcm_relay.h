#pragma once
// An LCM relay that impairs the robot's link: it joins two LCM URLs (two multicast groups, e.g.
// inside one private network namespace) - the robot side, where the simulator or a hardware
// driver speaks, and the control side, where the controller, logger and tools speak - and
// forwards between them:
//   robot -> control: every channel except the to-robot ones (ROBOT_STATE, ...);
//   control -> robot: ROBOT_COMMAND and SIM_CONTROL.
// The impaired channels (ROBOT_STATE and ROBOT_COMMAND by default) lose, delay, duplicate and
// reorder messages by seeded random choice, like tc netem, but per channel (netem on `lo`
// would hit every channel, and this kernel has no sch_netem). A blackout drops every message
// of the impaired channels for a while. Everything else is forwarded at once, unimpaired.
// The two directions use disjoint channel sets, so nothing the relay publishes comes back to it.
//
//   Impairment imp{.loss = 0.05, .delay_ms = 2};
//   LcmRelay relay({.robot_url = "udpm://239.255.76.68:7668?ttl=0",
//                   .control_url = "udpm://239.255.76.67:7667?ttl=0", .impairment = imp});
//   relay.run(stop_flag);  // until stop != 0; relay.stats() per channel
#include <lcm/lcm-cpp.hpp>

#include <csignal>
#include <cstdint>
#include <map>
#include <queue>
#include <random>
#include <string>
#include <vector>

namespace evoloco {

/// How the impaired channels are treated; probabilities in [0, 1], times in ms.
struct Impairment {
  double loss = 0;        ///< probability a message is dropped
  double delay_ms = 0;    ///< every message is held this long
  double jitter_ms = 0;   ///< plus a uniform extra delay in [0, jitter_ms]
  double duplicate = 0;   ///< probability a message is sent twice
  double reorder = 0;     ///< probability a message is held back reorder_ms more (overtaken)
  double reorder_ms = 3;  ///< extra hold of a reordered message
  uint64_t seed = 1;      ///< every random choice flows from this seed (per channel streams)
  bool any() const {
    return loss > 0 || delay_ms > 0 || jitter_ms > 0 || duplicate > 0 || reorder > 0;
  }
};

struct RelayOptions {
  std::string robot_url;       ///< the robot (simulator, driver) side
  std::string control_url;     ///< the controller, logger, tools side
  std::string channel_suffix;  ///< appended to every channel name below
  /// Base channel names that go control -> robot; every other channel goes robot -> control.
  std::vector<std::string> to_robot{"ROBOT_COMMAND", "SIM_CONTROL"};
  /// Base channel names that are impaired (either direction).
  std::vector<std::string> impaired{"ROBOT_STATE", "ROBOT_COMMAND"};
  Impairment impairment;
  double blackout_ms = 50;  ///< length of a blackout started by start_blackout()
};

/// Per-channel counters, as seen by the relay.
struct RelayChannelStats {
  int64_t received = 0;     ///< messages that arrived on the source side
  int64_t sent = 0;         ///< messages published on the other side (duplicates included)
  int64_t dropped = 0;      ///< lost by the loss probability
  int64_t blacked_out = 0;  ///< dropped during a blackout
  int64_t duplicated = 0;
  int64_t reordered = 0;
};

class LcmRelay {
 public:
  /// Opens both URLs; throws std::runtime_error naming the URL when LCM cannot start, and
  /// std::invalid_argument for a probability outside [0, 1] or a negative time.
  explicit LcmRelay(const RelayOptions& options);
  LcmRelay(const LcmRelay&) = delete;
  LcmRelay& operator=(const LcmRelay&) = delete;

  /// Relays until stop becomes non-zero; a non-zero blackout flag starts a blackout (and is
  /// reset), so a signal handler can trigger one. Returns 0.
  int run(const volatile std::sig_atomic_t& stop, volatile std::sig_atomic_t* blackout = nullptr);
  /// One round: waits up to timeout_ms for traffic or the next held message, relays.
  void spin(int timeout_ms);
  /// Drops every impaired message from now for options.blackout_ms.
  void start_blackout();
  int64_t blackouts() const { return blackouts_; }

  /// Channel (full name) -> counters.
  const std::map<std::string, RelayChannelStats>& stats() const { return stats_; }
  /// One line per channel: "ROBOT_STATE  received 1000 sent 950 dropped 50 ...".
  std::string stats_text() const;

 private:
  struct Held {
    int64_t release_ns;
    int64_t order;  // ties keep arrival order
    bool to_robot;
    std::string channel;
    std::vector<uint8_t> data;
    bool operator>(const Held& o) const {
      return release_ns != o.release_ns ? release_ns > o.release_ns : order > o.order;
    }
  };
  struct Stream {  // one seeded random stream per impaired channel
    std::mt19937_64 rng;
    double uniform();  // [0, 1), the same on every platform (not std::uniform_real_distribution)
  };
  static void on_robot(const lcm::ReceiveBuffer* rb, const std::string& channel, LcmRelay* self);
  static void on_control(const lcm::ReceiveBuffer* rb, const std::string& channel, LcmRelay* self);
  void forward(const lcm::ReceiveBuffer& rb, const std::string& channel, bool to_robot);
  void send(bool to_robot, const std::string& channel, const void* data, size_t size);
  void release_due(int64_t now_ns);
  bool is_impaired(const std::string& channel) const;

  const RelayOptions options_;
  lcm::LCM robot_;
  lcm::LCM control_;
  std::vector<std::string> to_robot_full_, impaired_full_;
  std::map<std::string, Stream> streams_;
  std::map<std::string, RelayChannelStats> stats_;
  std::priority_queue<Held, std::vector<Held>, std::greater<>> held_;
  int64_t order_ = 0;
  int64_t blackout_until_ns_ = -1;
  int64_t blackouts_ = 0;
};

}  // namespace evoloco
