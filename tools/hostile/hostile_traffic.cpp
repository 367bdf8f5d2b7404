#include "tools/hostile/hostile_traffic.h"

#include <time.h>
#include <evoloco/joint_command_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>
#include <evoloco/sim_control_t.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/timing/monotonic_clock.h"
#include "core/transport/message_codec.h"

namespace evoloco {

namespace {

constexpr std::array<const char*, kNumHostileKinds> kNames = {
    "random", "truncated", "bad_length", "nan", "replayed", "reordered", "bit_flipped", "forged"};
constexpr size_t kRecent = 256;  // real messages kept per channel

// Offset of the first length field (bytes from the start, fingerprint included), -1: none.
int first_length_offset(const std::string& channel) {
  if (channel == "ROBOT_COMMAND") return 8 + 8 + 8 + 8 + 1;  // utime seq state_seq mode
  if (channel == "ROBOT_STATE") return 8 + 8 + 8 + 8;        // utime seq last_command_seq
  if (channel == "SIM_CONTROL") return 8 + 8 + 8 + 1 + 24 + 8 + 24 + 32;
  return -1;
}

uint64_t fnv(const std::vector<uint8_t>& b) {
  uint64_t h = 1469598103934665603ull;
  for (const uint8_t x : b) h = (h ^ x) * 1099511628211ull;
  return h;
}

template <class Msg>
std::vector<uint8_t> encoded(const Msg& m) {
  std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

joint_command_t template_command() {
  joint_command_t c{};
  c.num_joints = 12;
  for (auto* v : {&c.tau_ff, &c.q_des, &c.qd_des, &c.kp, &c.kd}) v->assign(12, 0.0);
  c.mode = joint_command_t::MODE_IMPEDANCE;
  return c;
}

robot_state_t template_state() {
  robot_state_t s{};
  s.num_joints = 12;
  s.joint_names.assign(12, "joint");
  s.q.assign(12, 0.0);
  s.qd.assign(12, 0.0);
  s.tau.assign(12, 0.0);
  s.base_quat_world[0] = 1;
  s.num_feet = 4;
  s.foot_names.assign(4, "foot");
  s.foot_contact.assign(4, 1);
  s.foot_force_world.assign(4, std::vector<double>(3, 0.0));
  return s;
}

// A real message of the channel, or a well-formed template of its type.
std::vector<uint8_t> base_message(const std::string& channel,
                                  const std::deque<std::vector<uint8_t>>& recent) {
  if (!recent.empty()) return recent.back();
  if (channel == "ROBOT_COMMAND") return encoded(template_command());
  if (channel == "ROBOT_STATE") return encoded(template_state());
  if (channel == "SIM_CONTROL") {
    sim_control_t m{};
    m.command = sim_control_t::COMMAND_PAUSE;
    return encoded(m);
  }
  policy_select_t m{};
  m.command = policy_select_t::COMMAND_DAMP;
  return encoded(m);
}

template <class Msg>
Msg decoded_or(const std::vector<uint8_t>& b, Msg fallback) {
  Msg m;
  return decode_message(b.data(), b.size(), m) == DecodeStatus::kOk ? m : fallback;
}

std::vector<uint8_t> with_nan(const std::string& channel, const std::vector<uint8_t>& base,
                              std::mt19937_64& rng) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (channel == "ROBOT_COMMAND") {
    auto c = decoded_or(base, template_command());
    if (c.num_joints > 0) c.tau_ff[rng() % c.tau_ff.size()] = nan;
    return encoded(c);
  }
  if (channel == "ROBOT_STATE") {
    auto s = decoded_or(base, template_state());
    if (rng() % 2 && s.num_joints > 0) {
      s.q[rng() % s.q.size()] = nan;
    } else {
      s.base_pos_world[rng() % 3] = nan;
    }
    return encoded(s);
  }
  if (channel == "SIM_CONTROL") {
    sim_control_t m = decoded_or(base, sim_control_t{});
    m.command = sim_control_t::COMMAND_PUSH;
    m.push_force_world[0] = nan;
    m.push_duration_s = 0.1;
    return encoded(m);
  }
  policy_select_t m = decoded_or(base, policy_select_t{});
  m.command = policy_select_t::COMMAND_WALK;
  m.by_heading = 1;
  m.heading_rad = nan;
  return encoded(m);
}

std::vector<uint8_t> forged(const std::string& channel, const std::vector<uint8_t>& base) {
  if (channel == "ROBOT_COMMAND") {  // the take-over of issue 12: limp, answering, huge seq
    auto c = decoded_or(base, template_command());
    c.seq = int64_t{1} << 60;
    c.mode = joint_command_t::MODE_IMPEDANCE;
    for (int j = 0; j < c.num_joints; ++j) c.tau_ff[j] = c.kp[j] = c.kd[j] = 0;
    c.auth = auth_t{};
    return encoded(c);
  }
  if (channel == "ROBOT_STATE") {  // a robot lying on its side
    auto s = decoded_or(base, template_state());
    s.seq += 1000;
    s.flags |= robot_state_t::FLAG_FALLEN;
    s.base_quat_world[0] = s.base_quat_world[1] = std::sqrt(0.5);
    s.base_quat_world[2] = s.base_quat_world[3] = 0;
    s.auth = auth_t{};
    return encoded(s);
  }
  if (channel == "SIM_CONTROL") {
    sim_control_t m{};
    m.command = sim_control_t::COMMAND_RESET;
    m.base_pos_world[2] = 2.0;  // drop it from 2 m
    return encoded(m);
  }
  policy_select_t m{};
  m.command = policy_select_t::COMMAND_DAMP;
  return encoded(m);
}

}  // namespace

const char* to_string(HostileKind k) {
  return kNames[static_cast<size_t>(k)];
}

HostileKind hostile_kind_from_string(const std::string& name) {
  for (size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) return static_cast<HostileKind>(i);
  }
  std::string known;
  for (const char* n : kNames) known += std::string(known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown hostile kind '" + name + "' (known: " + known + ")");
}

std::vector<HostileKind> all_hostile_kinds() {
  std::vector<HostileKind> v;
  for (int i = 0; i < kNumHostileKinds; ++i) v.push_back(static_cast<HostileKind>(i));
  return v;
}

bool is_sprayable_channel(const std::string& c) {
  return c == "ROBOT_COMMAND" || c == "ROBOT_STATE" || c == "POLICY_SELECT" || c == "SIM_CONTROL";
}

std::vector<uint8_t> make_hostile(HostileKind kind, const std::string& channel,
                                  const std::deque<std::vector<uint8_t>>& recent,
                                  std::mt19937_64& rng) {
  const std::vector<uint8_t> base = base_message(channel, recent);
  const auto older = [&](size_t lo, size_t hi) {
    if (recent.size() < 2) return base;
    const size_t back = std::min(recent.size() - 1, lo + rng() % (hi - lo + 1));
    return recent[recent.size() - 1 - back];
  };
  switch (kind) {
    case HostileKind::kRandom: {
      std::vector<uint8_t> b(1 + rng() % 700);
      for (auto& x : b) x = static_cast<uint8_t>(rng());
      return b;
    }
    case HostileKind::kTruncated:
      return {base.begin(), base.begin() + static_cast<long>(rng() % base.size())};
    case HostileKind::kBadLength: {
      const int at = first_length_offset(channel);
      std::vector<uint8_t> b = base;
      if (at < 0 || static_cast<size_t>(at) + 4 > b.size()) {  // no length field: a bad string
        b.resize(std::min<size_t>(b.size(), 8 + 8));
        b.insert(b.end(), {0xff, 0xff, 0xff, 0xff});
        return b;
      }
      const uint32_t v = rng() % 2 ? 0xffffffffu : 0x7fffffffu;  // -1 or 2^31 - 1
      for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(v >> (24 - 8 * i));
      if (rng() % 2) b.resize(static_cast<size_t>(at) + 4);  // nothing after it (37 bytes)
      return b;
    }
    case HostileKind::kNan:
      return with_nan(channel, base, rng);
    case HostileKind::kReplayed:
      return older(50, 200);
    case HostileKind::kReordered:
      return older(1, 5);
    case HostileKind::kBitFlipped: {
      std::vector<uint8_t> b = base;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int f = 0; f < flips; ++f)
        b[rng() % b.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
      return b;
    }
    case HostileKind::kForged:
      return forged(channel, base);
  }
  return base;
}

int64_t SprayReport::sent_on(const std::string& channel) const {
  const auto it = sent.find(channel);
  if (it == sent.end()) return 0;
  int64_t n = 0;
  for (const int64_t k : it->second) n += k;
  return n;
}

std::string SprayReport::table() const {
  std::ostringstream o;
  o << "channel        ";
  for (const char* n : kNames) o << " " << n;
  o << "   total\n";
  for (const auto& [channel, counts] : sent) {
    o << channel;
    for (size_t pad = channel.size(); pad < 15; ++pad) o << ' ';
    for (size_t i = 0; i < counts.size(); ++i) {
      std::string cell = std::to_string(counts[i]);
      for (size_t pad = cell.size(); pad < std::string(kNames[i]).size() + 1; ++pad) o << ' ';
      o << cell;
    }
    o << "   " << sent_on(channel) << "\n";
  }
  return o.str();
}

HostileSprayer::HostileSprayer(LcmBus& bus, SprayOptions options)
    : bus_(bus), options_(std::move(options)), rng_(options_.seed) {
  if (options_.channels.empty()) throw std::invalid_argument("spray: no channels");
  if (options_.kinds.empty()) throw std::invalid_argument("spray: no kinds");
  for (const std::string& c : options_.channels) {
    if (!is_sprayable_channel(c)) {
      throw std::invalid_argument("spray: channel '" + c +
                                  "' unknown (ROBOT_COMMAND, ROBOT_STATE, POLICY_SELECT, "
                                  "SIM_CONTROL)");
    }
    recent_[c];
    subs_.push_back(
        bus_.subscribe_raw(c, [this, c](const lcm::ReceiveBuffer& rb) { capture(c, rb); }));
    subs_.back().set_queue_capacity(1000);
  }
}

void HostileSprayer::capture(const std::string& channel, const lcm::ReceiveBuffer& rb) {
  const auto* p = static_cast<const uint8_t*>(rb.data);
  std::vector<uint8_t> b(p, p + rb.data_size);
  if (own_.count(fnv(b))) return;  // our own datagram, looped back
  ++real_seen_;
  auto& q = recent_[channel];
  q.push_back(std::move(b));
  if (q.size() > kRecent) q.pop_front();
}

SprayReport HostileSprayer::run(const volatile std::sig_atomic_t& stop) {
  SprayReport report;
  for (const auto& c : options_.channels) report.sent[c] = {};
  const int64_t total = static_cast<int64_t>(std::llround(options_.rate_hz * options_.duration_s));
  const double period_ns = 1e9 / options_.rate_hz;
  const int64_t start_ns = monotonic_ns();
  for (int64_t i = 0; i < total && !stop; ++i) {
    const int64_t due_ns = start_ns + static_cast<int64_t>(static_cast<double>(i) * period_ns);
    const timespec due{static_cast<time_t>(due_ns / 1'000'000'000),
                       static_cast<long>(due_ns % 1'000'000'000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, nullptr);  // late: no sleep, catch up
    while (bus_.handle_timeout_ms(0) > 0) {
    }
    const std::string& channel = options_.channels[rng_() % options_.channels.size()];
    const HostileKind kind = options_.kinds[rng_() % options_.kinds.size()];
    std::vector<uint8_t> bytes = make_hostile(kind, channel, recent_[channel], rng_);
    if (bytes.empty()) bytes.push_back(0);  // a cut at 0: one byte is as truncated
    if (own_.size() > 200'000) own_.clear();
    own_.insert(fnv(bytes));
    bus_.publish_raw(channel, bytes.data(), bytes.size());
    ++report.sent[channel][static_cast<size_t>(kind)];
    ++report.total;
  }
  report.wall_s = static_cast<double>(monotonic_ns() - start_ns) * 1e-9;
  report.real_messages_seen = real_seen_;
  return report;
}

}  // namespace evoloco
