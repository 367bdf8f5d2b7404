#include "tools/faults/lcm_relay.h"

#include "core/timing/monotonic_clock.h"

#include <poll.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace evoloco {

namespace {

// FNV-1a: a channel's stream seed that is the same in every build (std::hash is not).
uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void check_probability(double p, const char* name) {
  if (!(p >= 0 && p <= 1)) {
    throw std::invalid_argument(std::string("relay: ") + name + " = " + std::to_string(p) +
                                " is not a probability in [0, 1]");
  }
}

void check_time(double ms, const char* name) {
  if (!(ms >= 0 && ms <= 60'000)) {
    throw std::invalid_argument(std::string("relay: ") + name + " = " + std::to_string(ms) +
                                " ms is not within [0, 60000]");
  }
}

}  // namespace

double LcmRelay::Stream::uniform() {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

LcmRelay::LcmRelay(const RelayOptions& options)
    : options_(options), robot_(options.robot_url), control_(options.control_url) {
  const Impairment& imp = options_.impairment;
  check_probability(imp.loss, "loss");
  check_probability(imp.duplicate, "duplicate");
  check_probability(imp.reorder, "reorder");
  check_time(imp.delay_ms, "delay");
  check_time(imp.jitter_ms, "jitter");
  check_time(imp.reorder_ms, "reorder delay");
  check_time(options_.blackout_ms, "blackout");
  if (options_.robot_url == options_.control_url) {
    throw std::invalid_argument("relay: the robot and control URLs are the same (" +
                                options_.robot_url + "): nothing to relay between");
  }
  if (!robot_.good()) throw std::runtime_error("relay: LCM cannot open " + options_.robot_url);
  if (!control_.good()) throw std::runtime_error("relay: LCM cannot open " + options_.control_url);
  for (const auto& c : options_.to_robot) to_robot_full_.push_back(c + options_.channel_suffix);
  for (const auto& c : options_.impaired) {
    impaired_full_.push_back(c + options_.channel_suffix);
    streams_[impaired_full_.back()].rng.seed(imp.seed ^ fnv1a(impaired_full_.back()));
  }
  // Robot side: everything, minus the to-robot channels (the relay's own output there).
  robot_.subscribeFunction(".*", &LcmRelay::on_robot, this)->setQueueCapacity(1000);
  // Control side: only the to-robot channels (so the relay never hears its own forwards).
  std::string regex;
  for (const auto& c : to_robot_full_) {
    std::string quoted;
    for (const char ch : c) {
      if (std::string("\\^$.|?*+()[]{}").find(ch) != std::string::npos) quoted += '\\';
      quoted += ch;
    }
    regex += (regex.empty() ? "" : "|") + quoted;
  }
  if (!regex.empty()) {
    control_.subscribeFunction("(" + regex + ")", &LcmRelay::on_control, this)
        ->setQueueCapacity(1000);
  }
}

bool LcmRelay::is_impaired(const std::string& channel) const {
  return std::find(impaired_full_.begin(), impaired_full_.end(), channel) != impaired_full_.end();
}

void LcmRelay::on_robot(const lcm::ReceiveBuffer* rb, const std::string& channel, LcmRelay* self) {
  const auto& to_robot = self->to_robot_full_;
  if (std::find(to_robot.begin(), to_robot.end(), channel) != to_robot.end()) return;
  self->forward(*rb, channel, false);
}

void LcmRelay::on_control(const lcm::ReceiveBuffer* rb, const std::string& channel,
                          LcmRelay* self) {
  self->forward(*rb, channel, true);
}

void LcmRelay::send(bool to_robot, const std::string& channel, const void* data, size_t size) {
  (to_robot ? robot_ : control_).publish(channel, data, static_cast<unsigned int>(size));
  ++stats_[channel].sent;
}

void LcmRelay::forward(const lcm::ReceiveBuffer& rb, const std::string& channel, bool to_robot) {
  RelayChannelStats& st = stats_[channel];
  ++st.received;
  if (!is_impaired(channel)) {
    send(to_robot, channel, rb.data, rb.data_size);
    return;
  }
  const int64_t now = monotonic_ns();
  if (now < blackout_until_ns_) {
    ++st.blacked_out;
    return;
  }
  const Impairment& imp = options_.impairment;
  Stream& s = streams_[channel];
  // Draw every number for every message, so one choice does not shift the others' streams.
  const double u_loss = s.uniform(), u_dup = s.uniform(), u_reorder = s.uniform(),
               u_jitter = s.uniform();
  if (u_loss < imp.loss) {
    ++st.dropped;
    return;
  }
  const bool duplicate = u_dup < imp.duplicate;
  const bool reorder = u_reorder < imp.reorder;
  double hold_ms = imp.delay_ms + u_jitter * imp.jitter_ms;
  if (reorder) {
    hold_ms += imp.reorder_ms;
    ++st.reordered;
  }
  if (duplicate) ++st.duplicated;
  const int copies = duplicate ? 2 : 1;
  if (hold_ms <= 0) {
    for (int i = 0; i < copies; ++i) send(to_robot, channel, rb.data, rb.data_size);
    return;
  }
  const auto* bytes = static_cast<const uint8_t*>(rb.data);
  for (int i = 0; i < copies; ++i) {
    held_.push(Held{now + static_cast<int64_t>(std::llround(hold_ms * 1e6)), order_++, to_robot,
                    channel, std::vector<uint8_t>(bytes, bytes + rb.data_size)});
  }
}

void LcmRelay::release_due(int64_t now) {
  while (!held_.empty() && held_.top().release_ns <= now) {
    const Held& h = held_.top();
    send(h.to_robot, h.channel, h.data.data(), h.data.size());
    held_.pop();
  }
}

void LcmRelay::start_blackout() {
  blackout_until_ns_ =
      monotonic_ns() + static_cast<int64_t>(std::llround(options_.blackout_ms * 1e6));
  ++blackouts_;
}

void LcmRelay::spin(int timeout_ms) {
  int64_t now = monotonic_ns();
  release_due(now);
  int wait_ms = timeout_ms;
  if (!held_.empty()) {
    const int64_t until = (held_.top().release_ns - now + 999'999) / 1'000'000;
    wait_ms = static_cast<int>(std::clamp<int64_t>(until, 0, timeout_ms));
  }
  pollfd fds[2] = {{robot_.getFileno(), POLLIN, 0}, {control_.getFileno(), POLLIN, 0}};
  // poll() has ms resolution: a held message due within the ms is released by a short sleep.
  if (poll(fds, 2, wait_ms) < 0) {
    if (errno != EINTR) throw std::runtime_error("relay: poll failed");
    return;
  }
  if (fds[0].revents & POLLIN) robot_.handle();
  if (fds[1].revents & POLLIN) control_.handle();
  // Everything else already queued, without waiting.
  while (robot_.handleTimeout(0) > 0) {
  }
  while (control_.handleTimeout(0) > 0) {
  }
  now = monotonic_ns();
  release_due(now);
  if (!held_.empty() && held_.top().release_ns - now < 1'000'000) {
    const int64_t ns = std::max<int64_t>(held_.top().release_ns - now, 0);
    const timespec ts{0, static_cast<long>(ns)};
    nanosleep(&ts, nullptr);
    release_due(monotonic_ns());
  }
}

int LcmRelay::run(const volatile std::sig_atomic_t& stop, volatile std::sig_atomic_t* blackout) {
  while (!stop) {
    if (blackout && *blackout) {
      *blackout = 0;
      start_blackout();
    }
    spin(10);
  }
  return 0;
}

std::string LcmRelay::stats_text() const {
  std::ostringstream o;
  for (const auto& [channel, s] : stats_) {
    o << channel << ": received " << s.received << ", sent " << s.sent;
    if (is_impaired(channel)) {
      o << ", dropped " << s.dropped << ", blacked out " << s.blacked_out << ", duplicated "
        << s.duplicated << ", reordered " << s.reordered;
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace evoloco
