#include "core/transport/lcm_bus.h"

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <utility>

namespace evoloco {

namespace {
std::string pick_url(const std::string& url) {
  if (!url.empty()) return url;
  if (const char* env = std::getenv("LCM_DEFAULT_URL"); env && *env) return env;
  return kDefaultLcmUrl;
}
}  // namespace

struct LcmBus::Subscription::Handler {
  std::function<void(const lcm::ReceiveBuffer&)> fn;
  void handle(const lcm::ReceiveBuffer* rb, const std::string&) { fn(*rb); }
};

LcmBus::Subscription::Subscription() = default;
LcmBus::Subscription::Subscription(Subscription&& other) noexcept {
  *this = std::move(other);
}

LcmBus::Subscription& LcmBus::Subscription::operator=(Subscription&& other) noexcept {
  if (this != &other) {
    if (lcm_ && sub_) lcm_->unsubscribe(sub_);
    lcm_ = std::exchange(other.lcm_, nullptr);
    sub_ = std::exchange(other.sub_, nullptr);
    handler_ = std::move(other.handler_);
  }
  return *this;
}

LcmBus::Subscription::~Subscription() {
  if (lcm_ && sub_) lcm_->unsubscribe(sub_);
}

void LcmBus::Subscription::set_queue_capacity(int n) {
  if (sub_) sub_->setQueueCapacity(n);
}

void add_bus_options(po::options_description& options) {
  options.add_options()("lcm.url", po::value<std::string>()->default_value(""),
                        "LCM URL; empty: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0")(
      "lcm.channel_suffix", po::value<std::string>()->default_value(""),
      "appended to every channel name, so parallel stacks can share one network");
}

BusOptions bus_options(const Config& config) {
  return {config.get<std::string>("lcm.url"), config.get<std::string>("lcm.channel_suffix")};
}

LcmBus::LcmBus(const BusOptions& options)
    : url_(pick_url(options.url)), suffix_(options.channel_suffix), lcm_(url_) {
  if (!lcm_.good()) {
    std::string hint;
    if (url_.rfind("udpm://", 0) == 0) {
      hint =
          ": no multicast route? On a host without a network: "
          "ip route add 224.0.0.0/4 dev lo (or run inside scripts/netns-run)";
    }
    throw TransportError("LCM could not start on '" + url_ + "'" + hint);
  }
}

std::string LcmBus::channel(const std::string& base) const {
  std::string name = base + suffix_;
  if (name.size() > 63) {
    throw TransportError("LCM channel name '" + name + "' is longer than 63 characters");
  }
  return name;
}

void LcmBus::publish_raw(const std::string& base_channel, const void* data, size_t size) {
  if (lcm_.publish(channel(base_channel), data, static_cast<unsigned>(size)) != 0) {
    throw TransportError("LCM publish on '" + channel(base_channel) + "' failed (" + url_ + ")");
  }
}

LcmBus::Subscription LcmBus::subscribe_raw(const std::string& base_channel,
                                           std::function<void(const lcm::ReceiveBuffer&)> fn,
                                           bool regex) {
  Subscription s;
  s.handler_ = std::make_unique<Subscription::Handler>();
  s.handler_->fn = std::move(fn);
  s.lcm_ = &lcm_;
  s.sub_ = lcm_.subscribe(regex ? base_channel : channel(base_channel),
                          &Subscription::Handler::handle, s.handler_.get());
  if (!s.sub_) throw TransportError("LCM subscribe to '" + base_channel + "' failed");
  return s;
}

int LcmBus::handle_timeout_ms(int timeout_ms) {
  const int r = lcm_.handleTimeout(timeout_ms);
  if (r < 0 && errno == EINTR) return 0;  // a signal (e.g. SIGTERM): let the caller check
  if (r < 0) throw TransportError("LCM handle failed on '" + url_ + "'");
  return r;
}

int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace evoloco
