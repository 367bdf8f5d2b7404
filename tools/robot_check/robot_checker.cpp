#include "tools/robot_check/robot_checker.h"

#include <poll.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace evoloco {

namespace {

constexpr double kTauFfBase = 0.5;  // N m
constexpr double kTauFfStep = 0.1;  // N m per joint index
constexpr double kSpoilTau = 3.0;   // N m added to tau_ff of a spoiled command

std::string fmt(const char* format, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

bool finite_all(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

RobotChecker::RobotChecker(LcmBus& bus, const CheckOptions& options) : bus_(bus), o_(options) {
  sub_ = bus_.subscribe<robot_state_t>("ROBOT_STATE",
                                       [this](const robot_state_t& s, int64_t) { on_state(s); });
  sub_.set_queue_capacity(1000);
  states_.reserve(20000);
}

void RobotChecker::on_state(const robot_state_t& s) {
  states_.push_back({s, monotonic_us()});
  if (!have_state_) {
    have_state_ = true;
    first_ = s;
  }
}

long RobotChecker::pump(double duration_s, const Maker& make,
                        const std::function<bool(const Received&)>& until) {
  const int64_t period_us = std::max<int64_t>(1, std::llround(1e6 / o_.command_rate_hz));
  int64_t now = monotonic_us();
  const int64_t end = now + std::llround(duration_s * 1e6);
  int64_t next_send = now;
  pollfd pfd{bus_.fileno(), POLLIN, 0};
  while (true) {
    now = monotonic_us();
    if (now >= end) return -1;
    if (make && have_state_ && now >= next_send) {
      send(make());
      next_send += period_us;
      if (next_send < now) next_send = now + period_us;  // skip, do not burst
    }
    const int64_t wake = make ? std::min(end, next_send) : end;
    const int64_t wait_us = std::max<int64_t>(0, wake - now);
    const timespec ts{static_cast<time_t>(wait_us / 1'000'000),
                      static_cast<long>(wait_us % 1'000'000) * 1000};
    if (ppoll(&pfd, 1, &ts, nullptr) > 0) {
      const size_t before = states_.size();
      while (bus_.handle_timeout_ms(0) > 0) {
      }
      if (until) {
        for (size_t i = before; i < states_.size(); ++i) {
          if (until(states_[i])) return static_cast<long>(i);
        }
      }
    }
  }
}

joint_command_t RobotChecker::good_command() {
  joint_command_t c{};
  c.utime = wall_utime();
  c.seq = ++seq_;
  c.state_seq = states_.back().state.seq;
  c.mode = joint_command_t::MODE_IMPEDANCE;
  c.num_joints = n_;
  c.tau_ff.resize(n_);
  for (int i = 0; i < n_; ++i) c.tau_ff[i] = kTauFfBase + kTauFfStep * i;
  c.q_des = q_des_;
  c.qd_des.assign(n_, 0.0);
  c.kp.assign(n_, o_.kp);
  c.kd.assign(n_, o_.kd);
  return c;
}

void RobotChecker::send(const joint_command_t& cmd) {
  if (bus_.authenticated()) {
    Wire w{bus_.encode_for("ROBOT_COMMAND", cmd), cmd.seq};
    bus_.publish_raw("ROBOT_COMMAND", w.bytes.data(), w.bytes.size());
    if (sent_.size() >= 64) sent_.erase(sent_.begin());
    sent_.push_back(std::move(w));
  } else {
    bus_.publish("ROBOT_COMMAND", cmd);
  }
  last_send_us_ = monotonic_us();
}

double RobotChecker::law(int i, const robot_state_t& s) const {
  const double tau = joint_impedance_torque(kTauFfBase + kTauFfStep * i, o_.kp, q_des_[i], s.q[i],
                                            o_.kd, 0.0, s.qd[i]);
  const bool known = static_cast<int>(o_.effort_limits.size()) == n_;
  return clamp_joint_torque(tau, known ? o_.effort_limits[i] : kNoTorqueLimit);
}

double RobotChecker::law_error(const robot_state_t& prev, const robot_state_t& s) const {
  const auto worst = [&](const robot_state_t& at) {
    double w = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < n_; ++i) {
      const double expected = law(i, at);
      const double tol = o_.law_tolerance_nm + 0.02 * std::abs(expected);
      const double err = std::abs(s.tau[i] - expected);
      w = std::max(w, std::isfinite(err) ? err - tol : std::numeric_limits<double>::infinity());
    }
    return w;
  };
  return std::min(worst(prev), worst(s));
}

bool RobotChecker::dissipative(const robot_state_t& prev, const robot_state_t& s) const {
  for (int i = 0; i < n_; ++i) {
    const double qd = std::max(std::abs(prev.qd[i]), std::abs(s.qd[i]));
    if (!std::isfinite(s.tau[i]) || std::abs(s.tau[i]) > o_.damping_kd_max * qd + 0.05) {
      return false;
    }
  }
  return true;
}

CheckResult RobotChecker::check_startup() {
  const int64_t t0 = monotonic_us();
  pump(o_.startup_timeout_s, nullptr, [](const Received&) { return true; });
  if (!have_state_) {
    const ChannelCounts c = bus_.counts("ROBOT_STATE");
    std::string why;
    if (c.unauthenticated > 0) why = ": states arrive without a MAC (the robot has no key)";
    if (c.bad_mac > 0) why = ": states arrive with a MAC that does not verify (another key?)";
    if (c.decode.dropped() > 0) why = ": states arrive but do not decode (" + c.decode.text() + ")";
    return {"state received", false,
            fmt("no ROBOT_STATE on %s within %.1f s%s", bus_.channel("ROBOT_STATE").c_str(),
                o_.startup_timeout_s, why.c_str())};
  }
  pump(0.1, nullptr);  // a few more states for the form check
  return {"state received", true,
          fmt("first state after %.0f ms, %d joints, %d feet",
              static_cast<double>(states_.front().recv_us - t0) * 1e-3, first_.num_joints,
              first_.num_feet)};
}

CheckResult RobotChecker::check_form() {
  std::ostringstream bad;
  const robot_state_t& s = first_;
  const auto n = static_cast<size_t>(std::max(0, s.num_joints));
  const auto nf = static_cast<size_t>(std::max(0, s.num_feet));
  if (s.num_joints <= 0) bad << "num_joints " << s.num_joints << "; ";
  if (s.joint_names.size() != n || s.q.size() != n || s.qd.size() != n || s.tau.size() != n) {
    bad << "joint arrays do not match num_joints; ";
  }
  if (s.foot_names.size() != nf || s.foot_contact.size() != nf || s.foot_force_world.size() != nf) {
    bad << "foot arrays do not match num_feet; ";
  }
  if (!finite_all(s.q) || !finite_all(s.qd) || !finite_all(s.tau)) bad << "non-finite joints; ";
  const double qn = std::sqrt(
      s.base_quat_world[0] * s.base_quat_world[0] + s.base_quat_world[1] * s.base_quat_world[1] +
      s.base_quat_world[2] * s.base_quat_world[2] + s.base_quat_world[3] * s.base_quat_world[3]);
  if (!(std::abs(qn - 1) < 1e-3)) bad << "base_quat_world norm " << qn << "; ";
  if (!o_.joint_names.empty() && s.joint_names != o_.joint_names) {
    bad << "joint names/order differ from the robot model (first: "
        << (s.joint_names.empty() ? "none" : s.joint_names[0]) << " vs " << o_.joint_names[0]
        << "); ";
  }
  if (!(s.last_command_seq == -1))
    bad << "last_command_seq " << s.last_command_seq << " before any command; ";
  if (!(s.flags & robot_state_t::FLAG_WATCHDOG)) bad << "no WATCHDOG flag before any command; ";
  const std::string text = bad.str();
  return {"state well-formed", text.empty(),
          text.empty() ? fmt("sizes, finite values, unit quaternion%s, damping before any command",
                             o_.joint_names.empty() ? "" : ", joint order of the robot model")
                       : text};
}

std::vector<CheckResult> RobotChecker::check_stream() {
  const size_t i0 = states_.size();
  const int64_t first_seq = seq_ + 1;
  pump(1.0, [this] { return good_command(); });
  last_good_seq_ = seq_;
  std::vector<CheckResult> rows;

  // Rate over the window (from the first to the last state received in it).
  const size_t count = states_.size() - i0;
  double rate = 0;
  if (count >= 2) {
    rate = static_cast<double>(count - 1) /
           (static_cast<double>(states_.back().recv_us - states_[i0].recv_us) * 1e-6);
  }
  rows.push_back({"state rate",
                  std::abs(rate - o_.state_rate_hz) <= o_.rate_tolerance * o_.state_rate_hz,
                  fmt("%.1f Hz over 1 s (expected %.0f Hz +- %.0f%%)", rate, o_.state_rate_hz,
                      o_.rate_tolerance * 100)});

  // Command application: states after the first 100 ms show our commands in force.
  size_t considered = 0, in_force = 0, law_ok = 0, law_n = 0, foreign = 0;
  double worst = -1e9;
  for (size_t i = std::max<size_t>(i0, 1); i < states_.size(); ++i) {
    const robot_state_t& s = states_[i].state;
    if (s.last_command_seq > seq_) ++foreign;
    if (states_[i].recv_us - states_[i0].recv_us < 100'000) continue;
    ++considered;
    const bool ours = s.last_command_seq >= first_seq && s.last_command_seq <= seq_;
    const bool tripped = s.flags & robot_state_t::FLAG_WATCHDOG;
    if (ours && !tripped) {
      ++in_force;
      ++law_n;
      const double e = law_error(states_[i - 1].state, s);
      worst = std::max(worst, e);
      if (e <= 0) ++law_ok;
    }
  }
  const double share = considered ? static_cast<double>(in_force) / considered : 0;
  rows.push_back(
      {"command applied", considered > 0 && share >= 0.9 && foreign == 0,
       fmt("%zu of %zu states show a checker command in force, no watchdog (need 90%%)%s", in_force,
           considered,
           foreign ? fmt("; %zu states name a command seq never sent", foreign).c_str() : "")});
  const double law_share = law_n ? static_cast<double>(law_ok) / law_n : 0;
  rows.push_back(
      {"torque law", law_n > 0 && law_share >= 0.95,
       fmt("tau = tau_ff + kp (q_des - q) + kd (qd_des - qd) [clamped] in %zu of %zu states "
           "(need 95%%); worst excess over tolerance %.3f N m",
           law_ok, law_n, worst)});
  return rows;
}

std::vector<CheckResult> RobotChecker::check_watchdog() {
  std::vector<double> delays_ms;
  int tripped_trials = 0;
  size_t damp_ok = 0, damp_n = 0;
  for (int t = 0; t < o_.watchdog_trials; ++t) {
    pump(0.2, [this] { return good_command(); });
    const int64_t sent = last_send_us_;
    const int64_t last = seq_;
    const long trip = pump(0.3, nullptr, [&](const Received& r) {
      return (r.state.flags & robot_state_t::FLAG_WATCHDOG) && r.state.last_command_seq == last;
    });
    if (trip < 0) continue;
    ++tripped_trials;
    delays_ms.push_back(static_cast<double>(states_[trip].recv_us - sent) * 1e-3);
    pump(0.01, nullptr);
    // Damping in the states after the first tripped one (a driver may flag a tick early).
    for (size_t i = trip + 1; i < states_.size(); ++i) {
      if (!(states_[i].state.flags & robot_state_t::FLAG_WATCHDOG)) continue;
      ++damp_n;
      if (dissipative(states_[i - 1].state, states_[i].state)) ++damp_ok;
    }
  }
  last_good_seq_ = seq_;
  std::vector<CheckResult> rows;
  rows.push_back({"watchdog trips", tripped_trials == o_.watchdog_trials,
                  fmt("%d of %d trials: WATCHDOG flag within 300 ms of the last command",
                      tripped_trials, o_.watchdog_trials)});
  std::ostringstream list;
  for (const double d : delays_ms) list << fmt("%.1f ", d);
  const double best =
      delays_ms.empty() ? NAN : *std::min_element(delays_ms.begin(), delays_ms.end());
  const bool early = std::any_of(delays_ms.begin(), delays_ms.end(),
                                 [&](double d) { return d < o_.watchdog_ms - 0.5; });
  rows.push_back(
      {"watchdog time",
       !delays_ms.empty() && !early && best <= o_.watchdog_ms + o_.watchdog_tolerance_ms,
       fmt("trip after %sms (need >= %.0f ms always, best <= %.0f ms)", list.str().c_str(),
           o_.watchdog_ms, o_.watchdog_ms + o_.watchdog_tolerance_ms)});
  rows.push_back({"damping on watchdog", damp_n > 0 && damp_ok == damp_n,
                  fmt("%zu of %zu tripped states: |tau| <= %.0f |qd| + 0.05 N m (commanded "
                      "torque dropped)",
                      damp_ok, damp_n, o_.damping_kd_max)});
  return rows;
}

CheckResult RobotChecker::check_rejected_do_not_feed() {
  pump(0.2, [this] { return good_command(); });
  const int64_t last = seq_;
  const int64_t sent = last_send_us_;
  const long trip = pump(
      0.3,
      [this] {
        joint_command_t c = good_command();
        c.state_seq = c.state_seq - o_.stale_age;
        return c;
      },
      [&](const Received& r) {
        return (r.state.flags & robot_state_t::FLAG_WATCHDOG) && r.state.last_command_seq == last;
      });
  last_good_seq_ = last;
  if (trip < 0) {
    return {
        "rejected commands keep no watchdog alive", false,
        "streaming stale commands at the command rate kept the robot out of damping for 300 ms"};
  }
  return {"rejected commands keep no watchdog alive", true,
          fmt("tripped %.1f ms after the last good command while stale ones kept coming",
              static_cast<double>(states_[trip].recv_us - sent) * 1e-3)};
}

CheckResult RobotChecker::check_clamp() {
  const double limit = o_.effort_limits[0];
  const double over = limit + 10;
  const Maker good = [this] { return good_command(); };
  pump(0.1, good);
  const size_t i0 = states_.size();
  const int64_t first = seq_ + 1;
  pump(0.02, [&] {
    joint_command_t c = good_command();
    c.tau_ff[0] = over;
    return c;
  });
  const int64_t last = seq_;
  pump(0.02, good);
  last_good_seq_ = seq_;
  size_t n = 0, ok = 0, acted = 0;
  double worst = 0;
  const auto raw = [&](const robot_state_t& at) {
    return joint_impedance_torque(over, o_.kp, q_des_[0], at.q[0], o_.kd, 0.0, at.qd[0]);
  };
  for (size_t i = std::max<size_t>(i0, 1); i < states_.size(); ++i) {
    const robot_state_t& s = states_[i].state;
    if (s.last_command_seq < first || s.last_command_seq > last ||
        (s.flags & robot_state_t::FLAG_WATCHDOG)) {
      continue;
    }
    ++n;
    // The law before the clamp, at the state the robot used (previous or same).
    const double raw_prev = raw(states_[i - 1].state), raw_same = raw(s);
    const double err = std::min(std::abs(s.tau[0] - clamp_joint_torque(raw_prev, limit)),
                                std::abs(s.tau[0] - clamp_joint_torque(raw_same, limit)));
    worst = std::max(worst, err);
    const bool must_clamp = std::min(raw_prev, raw_same) > limit + 1;
    if (must_clamp) ++acted;
    if (err <= 0.02 * limit + 0.05 &&
        (!must_clamp || (s.flags & robot_state_t::FLAG_TORQUE_CLAMPED))) {
      ++ok;
    }
  }
  return {"torque clamp", n > 0 && ok == n && acted > 0,
          fmt("tau_ff %.0f N m on %s (limit %.0f N m): %zu of %zu states show the clamped law "
              "(%zu beyond the limit, TORQUE_CLAMPED set); worst error %.2f N m",
              over, o_.joint_names.empty() ? "joint 0" : o_.joint_names[0].c_str(), limit, ok, n,
              acted, worst)};
}

CheckResult RobotChecker::check_rejection(const std::string& name, int32_t robot_state_t::*counter,
                                          const std::function<void(joint_command_t&)>& spoil,
                                          const WireMaker& wire) {
  const Maker good = [this] { return good_command(); };
  pump(0.1, good);
  last_good_seq_ = seq_;
  const int32_t before = states_.back().state.*counter;
  joint_command_t bad = good_command();
  for (double& t : bad.tau_ff) t += kSpoilTau;
  spoil(bad);
  const size_t i_bad = states_.size();
  if (wire) {
    const Wire w = wire(bad);
    bad.seq = w.seq;
    bus_.publish_raw("ROBOT_COMMAND", w.bytes.data(), w.bytes.size());
    last_send_us_ = monotonic_us();
  } else {
    send(bad);
  }
  const auto counted = [&](const Received& r) { return r.state.*counter > before; };
  // Quiet for half the watchdog time: the flag of the rejection must show before a good command
  // clears it.
  long at = pump(o_.watchdog_ms * 0.5e-3, nullptr, counted);
  bool flag_checked = false, flag_ok = false;
  if (at >= 0) {
    flag_checked = true;
    const robot_state_t& s = states_[at].state;
    flag_ok = (s.flags & robot_state_t::FLAG_CMD_REJECTED) && !s.reject_text.empty();
  } else {
    at = pump(0.3, good, counted);
  }
  pump(0.05, good);
  const int32_t rise = states_.back().state.*counter - before;
  // Not applied: no state names its seq (unless it repeats a good one) or shows its torque.
  bool applied = false;
  for (size_t i = std::max<size_t>(i_bad, 1); i < states_.size(); ++i) {
    const robot_state_t& s = states_[i].state;
    if (bad.seq != last_good_seq_ && s.last_command_seq == bad.seq) applied = true;
    if (s.flags & robot_state_t::FLAG_WATCHDOG) continue;
    double shift = 0;
    for (int j = 0; j < n_; ++j) shift += s.tau[j] - law(j, states_[i - 1].state);
    if (!std::isfinite(shift) || shift / n_ > kSpoilTau / 2) applied = true;
  }
  const bool pass = rise == 1 && !applied && (!flag_checked || flag_ok);
  std::string detail = fmt("counter +%d (need +1)", rise);
  if (flag_checked) {
    detail += flag_ok ? ", CMD_REJECTED flag and reject_text set"
                      : ", CMD_REJECTED flag or reject_text missing";
  } else {
    detail += rise > 0 ? ", flag not observable (the count came late)" : ", no rejection reported";
  }
  detail += applied ? ", APPLIED" : ", not applied";
  if (flag_checked && flag_ok) detail += ": \"" + states_[at].state.reject_text + "\"";
  return {name, pass, detail};
}

CheckResult RobotChecker::check_seq_order() const {
  size_t backwards = 0, repeats = 0, gaps = 0, time_back = 0;
  for (size_t i = 1; i < states_.size(); ++i) {
    const int64_t d = states_[i].state.seq - states_[i - 1].state.seq;
    if (d < 0) ++backwards;
    if (d == 0) ++repeats;
    if (d > 1) gaps += d - 1;
    if (states_[i].state.utime < states_[i - 1].state.utime) ++time_back;
  }
  const bool pass = backwards == 0 && repeats == 0 && time_back == 0;
  return {"state seq order", pass,
          fmt("%zu states: %zu seq decreases, %zu repeats, %zu utime decreases (need 0); %zu "
              "missing seq (lost or skipped)",
              states_.size(), backwards, repeats, time_back, gaps)};
}

std::vector<CheckResult> RobotChecker::run() {
  std::vector<CheckResult> rows;
  const auto note = [&](const char* what) {
    if (o_.verbose) std::fprintf(stderr, "evoloco-robot-check: %s\n", what);
  };
  note("waiting for ROBOT_STATE");
  rows.push_back(check_startup());
  if (!rows.back().pass) return rows;
  rows.push_back(check_form());
  n_ = std::max(0, first_.num_joints);
  if (!rows.back().pass || static_cast<int>(first_.q.size()) != n_) return rows;
  q_des_.resize(n_);
  for (int i = 0; i < n_; ++i) q_des_[i] = first_.q[i] + (i % 2 ? -1 : 1) * o_.q_offset_rad;

  note("streaming hold commands");
  for (auto& r : check_stream()) rows.push_back(r);
  note("watchdog trials");
  for (auto& r : check_watchdog()) rows.push_back(r);
  rows.push_back(check_rejected_do_not_feed());
  if (o_.clamp && static_cast<int>(o_.effort_limits.size()) == n_ && o_.effort_limits[0] > 0) {
    note("torque clamp");
    rows.push_back(check_clamp());
  }
  note("bad commands");
  rows.push_back(check_rejection("reject stale (old state_seq)", &robot_state_t::rejected_stale,
                                 [this](joint_command_t& c) { c.state_seq -= o_.stale_age; }));
  rows.push_back(check_rejection("reject stale (future state_seq)", &robot_state_t::rejected_stale,
                                 [this](joint_command_t& c) { c.state_seq += o_.stale_age; }));
  rows.push_back(check_rejection("reject out-of-order (repeated seq)",
                                 &robot_state_t::rejected_out_of_order,
                                 [](joint_command_t& c) { c.seq -= 1; }));
  rows.push_back(check_rejection("reject non-finite (NaN tau_ff)",
                                 &robot_state_t::rejected_nonfinite,
                                 [](joint_command_t& c) { c.tau_ff[c.num_joints / 2] = NAN; }));
  rows.push_back(check_rejection("reject non-finite (Inf kp)", &robot_state_t::rejected_nonfinite,
                                 [](joint_command_t& c) { c.kp[1] = INFINITY; }));
  rows.push_back(check_rejection("reject mis-sized (num_joints - 1)", &robot_state_t::rejected_size,
                                 [](joint_command_t& c) {
                                   c.num_joints -= 1;
                                   for (auto* v : {&c.tau_ff, &c.q_des, &c.qd_des, &c.kp, &c.kd}) {
                                     v->pop_back();
                                   }
                                 }));
  rows.push_back(check_rejection("reject negative gain (kd < 0)", &robot_state_t::rejected_gains,
                                 [](joint_command_t& c) { c.kd[0] = -1; }));
  if (bus_.authenticated()) {
    note("authentication");
    for (auto& r : check_authentication()) rows.push_back(r);
  }
  // Leave the robot in damping: stop commanding.
  rows.push_back(check_seq_order());
  return rows;
}

std::vector<CheckResult> RobotChecker::check_authentication() {
  std::vector<CheckResult> rows;
  const auto plain = [](const joint_command_t& c) {
    joint_command_t u = c;
    u.auth = auth_t{};
    std::vector<uint8_t> b(static_cast<size_t>(u.getEncodedSize()));
    u.encode(b.data(), 0, static_cast<int>(b.size()));
    return b;
  };
  rows.push_back(check_rejection(
      "reject unauthenticated (no MAC)", &robot_state_t::rejected_unauthenticated,
      [](joint_command_t&) {},
      [&](const joint_command_t& c) {
        return Wire{plain(c), c.seq};
      }));
  rows.push_back(check_rejection(
      "reject forged (another key)", &robot_state_t::rejected_bad_mac, [](joint_command_t&) {},
      [&](const joint_command_t& c) {
        std::array<uint8_t, kKeyBytes> other{};
        for (size_t i = 0; i < other.size(); ++i) other[i] = static_cast<uint8_t>(i * 37 + 11);
        MessageAuthenticator forger(other);
        std::vector<uint8_t> b = plain(c);
        forger.sign(bus_.channel("ROBOT_COMMAND"), b.data(), b.size(), wall_utime());
        return Wire{b, c.seq};
      }));
  rows.push_back(check_rejection(
      "reject tampered (one byte of a signed command)", &robot_state_t::rejected_bad_mac,
      [](joint_command_t&) {},
      [&](const joint_command_t& c) {
        std::vector<uint8_t> b = bus_.encode_for("ROBOT_COMMAND", c);
        b[b.size() / 2] ^= 0x10;
        return Wire{b, c.seq};
      }));
  rows.push_back(check_rejection(
      "reject replayed (a good command sent again)", &robot_state_t::rejected_replayed,
      [](joint_command_t&) {},
      [&](const joint_command_t& c) {
        // An older good command than the newest (its seq would show if it were applied again).
        return sent_.size() >= 10 ? sent_[sent_.size() - 10] : Wire{plain(c), c.seq};
      }));
  rows.push_back(check_rejection(
      "reject replayed (utime outside the window)", &robot_state_t::rejected_replayed,
      [](joint_command_t&) {},
      [&](const joint_command_t& c) {
        return Wire{bus_.encode_for("ROBOT_COMMAND", c, wall_utime() - 60'000'000), c.seq};
      }));
  return rows;
}

void print_table(const std::vector<CheckResult>& rows, std::FILE* out) {
  size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.name.size());
  int failed = 0;
  for (const auto& r : rows) {
    std::fprintf(out, "%s  %-*s  %s\n", r.pass ? "PASS" : "FAIL", static_cast<int>(width),
                 r.name.c_str(), r.detail.c_str());
    failed += r.pass ? 0 : 1;
  }
  std::fprintf(out, "%s: %zu checks, %d failed\n", failed ? "NOT CONFORMANT" : "CONFORMANT",
               rows.size(), failed);
}

bool all_passed(const std::vector<CheckResult>& rows) {
  return !rows.empty() &&
         std::all_of(rows.begin(), rows.end(), [](const CheckResult& r) { return r.pass; });
}

}  // namespace evoloco
