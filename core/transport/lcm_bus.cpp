#include "core/transport/lcm_bus.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
  LcmBus* bus = nullptr;
  std::function<void(const lcm::ReceiveBuffer&)> fn;
  void handle(const lcm::ReceiveBuffer* rb, const std::string& channel) {
    bus->dispatch_channel_ = channel;
    try {
      fn(*rb);
    } catch (...) {  // must not unwind through LCM's C code
      if (!bus->handler_error_) bus->handler_error_ = std::current_exception();
    }
  }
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
      "appended to every channel name, so parallel stacks can share one network")(
      "security.key_file", po::value<std::string>()->default_value(""),
      "32-byte key file (mode 0600, made by evoloco-keygen): sign and check ROBOT_COMMAND, "
      "ROBOT_STATE, POLICY_SELECT and SIM_CONTROL; empty: no authentication")(
      "security.window_ms", po::value<int64_t>()->default_value(1000),
      "an authenticated message whose utime is further than this from the local wall clock is "
      "refused as replayed (ms)");
}

BusOptions bus_options(const Config& config) {
  BusOptions o;
  o.url = config.get<std::string>("lcm.url");
  o.channel_suffix = config.get<std::string>("lcm.channel_suffix");
  o.key_file = config.get<std::string>("security.key_file");
  if (!o.key_file.empty()) o.key_file = config.get_path("security.key_file").string();
  o.auth_window_ms = config.get<int64_t>("security.window_ms");
  if (o.auth_window_ms <= 0) {
    throw ConfigError("security.window_ms must be positive (got " +
                      std::to_string(o.auth_window_ms) + ")");
  }
  o.program = config.program();
  return o;
}

namespace {
// udpm://...?ttl=N with N > 0 reaches other hosts.
bool leaves_host(const std::string& url) {
  if (url.rfind("udpm://", 0) != 0) return false;
  const size_t at = url.find("ttl=");
  if (at == std::string::npos) return false;  // LCM's default ttl is 0
  return std::atoi(url.c_str() + at + 4) > 0;
}
}  // namespace

LcmBus::LcmBus(const BusOptions& options)
    : options_(options), url_(pick_url(options.url)), suffix_(options.channel_suffix), lcm_(url_) {
  if (!options.key_file.empty()) {
    auth_.emplace(load_key_file(options.key_file));
  } else if (leaves_host(url_)) {
    std::fprintf(stderr,
                 "\n%s: WARNING: LCM URL '%s' reaches other hosts and no security.key_file is "
                 "set:\n  anyone on that network can command this robot. Set "
                 "--security.key_file (docs/lcm-interface.md, \"Authentication\").\n\n",
                 options.program.c_str(), url_.c_str());
  }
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
  s.handler_->bus = this;
  s.handler_->fn = std::move(fn);
  s.lcm_ = &lcm_;
  s.sub_ = lcm_.subscribe(regex ? base_channel : channel(base_channel),
                          &Subscription::Handler::handle, s.handler_.get());
  if (!s.sub_) throw TransportError("LCM subscribe to '" + base_channel + "' failed");
  return s;
}

int LcmBus::handle_timeout_ms(int timeout_ms) {
  const int r = lcm_.handleTimeout(timeout_ms);
  if (handler_error_) std::rethrow_exception(std::exchange(handler_error_, nullptr));
  if (r < 0 && errno == EINTR) return 0;  // a signal (e.g. SIGTERM): let the caller check
  if (r < 0) throw TransportError("LCM handle failed on '" + url_ + "'");
  return r;
}

void LcmBus::finish_trailer(const std::string& base_channel, uint8_t* bytes, size_t size,
                            std::optional<int64_t> utime_us) {
  if (size < 8 + kAuthTrailerBytes) throw TransportError("message too short for its auth trailer");
  if (auth_) {
    auth_->sign(channel(base_channel), bytes, size, utime_us.value_or(wall_utime()));
  } else {
    std::memset(bytes + size - kAuthTrailerBytes, 0, kAuthTrailerBytes);
  }
}

bool LcmBus::authentic(const std::string& channel_name, const uint8_t* bytes, size_t size,
                       ChannelCounts& counts, ReplayGuard& guard) {
  AuthTrailer trailer;
  AuthVerdict v = auth_->check(channel_name, bytes, size, trailer);
  if (v == AuthVerdict::kAuthentic) v = guard.accept(trailer, wall_utime());
  switch (v) {
    case AuthVerdict::kAuthentic:
      return true;
    case AuthVerdict::kUnauthenticated:
      ++counts.unauthenticated;
      last_auth_refusal_ = channel_name + ": no MAC (the sender has no security.key_file)";
      break;
    case AuthVerdict::kBadMac:
      ++counts.bad_mac;
      last_auth_refusal_ = channel_name + ": MAC does not verify (forged, tampered or another key)";
      break;
    case AuthVerdict::kReplayed:
      ++counts.replayed;
      last_auth_refusal_ = channel_name + ": replayed: " + guard.last_refusal();
      break;
  }
  return false;
}

int64_t LcmBus::decode_errors() const {
  int64_t n = 0;
  for (const auto& [name, c] : counts_) n += c.decode.dropped();
  return n;
}

int64_t LcmBus::auth_errors() const {
  int64_t n = 0;
  for (const auto& [name, c] : counts_) n += c.auth_dropped();
  return n;
}

ChannelCounts LcmBus::counts(const std::string& base_channel) const {
  const auto it = counts_.find(base_channel);
  return it == counts_.end() ? ChannelCounts{} : it->second;
}

std::string LcmBus::drop_text() const {
  std::string out;
  for (const auto& [name, c] : counts_) {
    if (c.dropped() == 0) continue;
    std::string kinds = c.decode.dropped() ? c.decode.text() : "";
    for (const auto& [label, n] :
         {std::pair<const char*, int64_t>{"unauthenticated", c.unauthenticated},
          {"bad_mac", c.bad_mac},
          {"replayed", c.replayed}}) {
      if (n == 0) continue;
      if (!kinds.empty()) kinds += ", ";
      kinds += std::string(label) + " " + std::to_string(n);
    }
    if (!out.empty()) out += "; ";
    out += name + " " + kinds;
  }
  return out;
}

int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace evoloco
