#pragma once
// A small typed wrapper over lcm::LCM: the URL and a channel suffix from config, typed
// publish/subscribe with std::function handlers, and a clear error when LCM cannot start.
//
//   LcmBus bus({.url = "udpm://239.255.76.67:7667?ttl=0", .channel_suffix = ""});
//   auto sub = bus.subscribe<evoloco::robot_state_t>("ROBOT_STATE", [&](const auto& msg) {...});
//   bus.publish("ROBOT_COMMAND", command);
//   bus.handle_timeout_ms(10);
#include <lcm/lcm-cpp.hpp>

#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config/config.h"
#include "core/security/message_auth.h"
#include "core/transport/message_codec.h"

namespace evoloco {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The project's default LCM URL: multicast that never leaves the host.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

struct BusOptions {
  std::string url{};                // "" -> $LCM_DEFAULT_URL, else kDefaultLcmUrl
  std::string channel_suffix{};     // appended to every channel name, e.g. "_sim2"
  std::string key_file{};           // "": no authentication; else the 32-byte key (mode 0600)
  int64_t auth_window_ms = 1000;    // how far an authenticated message's utime may be from now
  std::string program = "evoloco";  // names the process in warnings
};

/// Adds lcm.url, lcm.channel_suffix, security.key_file and security.window_ms to a program's
/// options, and reads them back.
void add_bus_options(po::options_description& options);
BusOptions bus_options(const Config& config);

/// Types whose messages carry an auth_t trailer (docs/lcm-interface.md, "Authentication").
template <class Msg>
concept Authenticated = requires(Msg m) {
  m.auth.mac[0];
};

/// What a subscription dropped, per kind (index: DecodeStatus / AuthVerdict).
struct ChannelCounts {
  DecodeCounts decode;  // kOk: delivered to the handler
  int64_t unauthenticated = 0;
  int64_t bad_mac = 0;  // forged or tampered
  int64_t replayed = 0;
  int64_t auth_dropped() const { return unauthenticated + bad_mac + replayed; }
  int64_t dropped() const { return decode.dropped() + auth_dropped(); }
};

class LcmBus {
 public:
  // A subscription; unsubscribes when destroyed. Must not outlive its bus.
  class Subscription {
   public:
    Subscription();
    Subscription(Subscription&& other) noexcept;
    Subscription& operator=(Subscription&& other) noexcept;
    ~Subscription();
    void set_queue_capacity(int n);

   private:
    friend class LcmBus;
    struct Handler;
    lcm::LCM* lcm_ = nullptr;
    lcm::Subscription* sub_ = nullptr;  // owned by lcm::LCM, released by unsubscribe
    std::unique_ptr<Handler> handler_;
  };

  explicit LcmBus(const BusOptions& options);
  LcmBus(const LcmBus&) = delete;
  LcmBus& operator=(const LcmBus&) = delete;

  const std::string& url() const { return url_; }
  // Full channel name: base + suffix; throws when longer than LCM's 63 characters.
  std::string channel(const std::string& base) const;

  /// Publishes `msg`. Authenticated types are signed when the bus has a key, and go with a
  /// zero trailer when it has none.
  template <class Msg>
  void publish(const std::string& base_channel, const Msg& msg) {
    std::lock_guard lock(publish_mutex_);
    const int size = msg.getEncodedSize();
    // The buffer only grows: steady traffic does not allocate.
    if (static_cast<size_t>(size) > publish_buffer_.size()) publish_buffer_.resize(size);
    if (msg.encode(publish_buffer_.data(), 0, size) != size) {
      throw TransportError("LCM encoding for '" + channel(base_channel) +
                           "' failed (a count field disagrees with its array)");
    }
    if constexpr (Authenticated<Msg>) {
      finish_trailer(base_channel, publish_buffer_.data(), static_cast<size_t>(size));
    }
    publish_raw(base_channel, publish_buffer_.data(), static_cast<size_t>(size));
  }
  /// The bytes publish() would send for `msg` on `base_channel`: signed when the bus has a key
  /// (each call takes the next counter), with a zero trailer when not. `utime_us` overrides the
  /// trailer's send time (conformance checks of the replay window).
  template <class Msg>
  requires Authenticated<Msg> std::vector<uint8_t> encode_for(
      const std::string& base_channel, const Msg& msg,
      std::optional<int64_t> utime_us = std::nullopt) {
    std::vector<uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
    msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    std::lock_guard lock(publish_mutex_);
    finish_trailer(base_channel, bytes.data(), bytes.size(), utime_us);
    return bytes;
  }
  // Publishes bytes already encoded (e.g. an archive file) as they are.
  void publish_raw(const std::string& base_channel, const void* data, size_t size);

  /// Handler gets the decoded message and the receive time (us). Every message goes through
  /// decode_message (and, for authenticated types on a keyed bus, the MAC and replay checks)
  /// first; what fails is counted per kind (counts()) and dropped. The handler's message is
  /// reused from one call to the next, so steady traffic does not allocate.
  template <class Msg>
  [[nodiscard]] Subscription subscribe(const std::string& base_channel,
                                       std::function<void(const Msg&, int64_t recv_utime)> fn) {
    ChannelCounts& counts = counts_[base_channel];
    ReplayGuard* guard = nullptr;
    if constexpr (Authenticated<Msg>) {
      if (auth_) guard = &guards_.emplace_back(options_.auth_window_ms * 1000);
    }
    return subscribe_raw(base_channel, [this, &counts, guard, fn = std::move(fn),
                                        msg = Msg{}](const lcm::ReceiveBuffer& rb) mutable {
      if (accept<Msg>(dispatch_channel_, rb, counts, guard, msg)) fn(msg, rb.recv_utime);
    });
  }
  [[nodiscard]] Subscription subscribe_raw(const std::string& base_channel,
                                           std::function<void(const lcm::ReceiveBuffer&)> fn,
                                           bool regex = false);

  // Dispatches pending messages; waits at most timeout_ms. Returns the number handled (0/1)
  // or throws on an LCM error. An exception thrown by a handler never crosses LCM's C
  // dispatch: it is kept and rethrown here, after LCM has returned.
  int handle_timeout_ms(int timeout_ms);
  int fileno() { return lcm_.getFileno(); }
  /// Messages dropped undecoded on every subscription (all kinds but authentication).
  int64_t decode_errors() const;
  /// Messages dropped as unauthenticated, forged or replayed on every subscription.
  int64_t auth_errors() const;
  /// Drop counts of one subscribed channel (base name); zero counts if never subscribed.
  ChannelCounts counts(const std::string& base_channel) const;
  /// "ROBOT_COMMAND truncated 2, bad_mac 5; SIM_CONTROL unauthenticated 1", "" when nothing was
  /// dropped. For exit lines and CONTROLLER_STATUS.
  std::string drop_text() const;
  /// Why the newest authentication refusal happened, "" when none.
  const std::string& last_auth_refusal() const { return last_auth_refusal_; }
  bool authenticated() const { return auth_.has_value(); }
  lcm::LCM& lcm() { return lcm_; }

 private:
  template <class Msg>
  bool accept(const std::string& channel_name, const lcm::ReceiveBuffer& rb, ChannelCounts& counts,
              ReplayGuard* guard, Msg& msg) {
    const auto* bytes = static_cast<const uint8_t*>(rb.data);
    const size_t size = rb.data_size;
    if (guard) {
      if (read_fingerprint(bytes, size) != static_cast<uint64_t>(Msg::getHash())) {
        ++counts.decode[DecodeStatus::kForeignFingerprint];
        return false;
      }
      if (!authentic(channel_name, bytes, size, counts, *guard)) return false;
    }
    const DecodeStatus status = decode_message(bytes, size, msg);
    ++counts.decode[status];
    return status == DecodeStatus::kOk;
  }
  bool authentic(const std::string& channel_name, const uint8_t* bytes, size_t size,
                 ChannelCounts& counts, ReplayGuard& guard);
  void finish_trailer(const std::string& base_channel, uint8_t* bytes, size_t size,
                      std::optional<int64_t> utime_us = std::nullopt);

  BusOptions options_;
  std::string url_;
  std::string suffix_;
  lcm::LCM lcm_;
  std::optional<MessageAuthenticator> auth_;
  std::map<std::string, ChannelCounts> counts_;  // by base channel; nodes never move
  std::deque<ReplayGuard> guards_;               // one per authenticated subscription
  std::mutex publish_mutex_;
  std::vector<uint8_t> publish_buffer_;
  std::exception_ptr handler_error_;  // thrown inside a handler; rethrown by handle_timeout_ms
  std::string last_auth_refusal_;
  std::string dispatch_channel_;  // full name of the message being dispatched
};

// Wall clock in microseconds (the utime of messages).
int64_t wall_utime();

}  // namespace evoloco
