#pragma once
// A small typed wrapper over lcm::LCM: the URL and a channel suffix from config, typed
// publish/subscribe with std::function handlers, and a clear error when LCM cannot start.
//
//   LcmBus bus({.url = "udpm://239.255.76.67:7667?ttl=0", .channel_suffix = ""});
//   auto sub = bus.subscribe<evoloco::robot_state_t>("ROBOT_STATE", [&](const auto& msg) {...});
//   bus.publish("ROBOT_COMMAND", command);
//   bus.handle_timeout_ms(10);
#include <lcm/lcm-cpp.hpp>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/config/config.h"

namespace evoloco {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The project's default LCM URL: multicast that never leaves the host.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

struct BusOptions {
  std::string url;             // "" -> $LCM_DEFAULT_URL, else kDefaultLcmUrl
  std::string channel_suffix;  // appended to every channel name, e.g. "_sim2"
};

// Adds lcm.url and lcm.channel_suffix to a program's options, and reads them back.
void add_bus_options(po::options_description& options);
BusOptions bus_options(const Config& config);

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

  template <class Msg>
  void publish(const std::string& base_channel, const Msg& msg) {
    if (lcm_.publish(channel(base_channel), &msg) != 0) {
      throw TransportError("LCM publish on '" + channel(base_channel) + "' failed (" + url_ + ")");
    }
  }
  // Publishes bytes already encoded (e.g. an archive file) as they are.
  void publish_raw(const std::string& base_channel, const void* data, size_t size);

  // Handler gets the decoded message and the receive time (us). Messages that fail to decode
  // are counted (decode_errors()) and dropped.
  template <class Msg>
  [[nodiscard]] Subscription subscribe(const std::string& base_channel,
                                       std::function<void(const Msg&, int64_t recv_utime)> fn) {
    return subscribe_raw(base_channel, [this, fn = std::move(fn)](const lcm::ReceiveBuffer& rb) {
      Msg msg;
      if (msg.decode(rb.data, 0, rb.data_size) < 0) {
        ++decode_errors_;
        return;
      }
      fn(msg, rb.recv_utime);
    });
  }
  [[nodiscard]] Subscription subscribe_raw(const std::string& base_channel,
                                           std::function<void(const lcm::ReceiveBuffer&)> fn,
                                           bool regex = false);

  // Dispatches pending messages; waits at most timeout_ms. Returns the number handled (0/1)
  // or throws on an LCM error.
  int handle_timeout_ms(int timeout_ms);
  int fileno() { return lcm_.getFileno(); }
  int64_t decode_errors() const { return decode_errors_; }
  lcm::LCM& lcm() { return lcm_; }

 private:
  std::string url_;
  std::string suffix_;
  lcm::LCM lcm_;
  int64_t decode_errors_ = 0;
};

// Wall clock in microseconds (the utime of messages).
int64_t wall_utime();

}  // namespace evoloco
