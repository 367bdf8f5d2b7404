#include "controller/controller_node.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/archive/archive_file.h"
#include "core/timing/rate_loop.h"

namespace evoloco {

namespace {
constexpr size_t kWindow = 1000;  // ticks per timing window
// Lockstep: a state up to this many seqs older than the last one answered is a late duplicate;
// further back is a robot that started again.
constexpr int64_t kLateWindow = 100;
}  // namespace

ControllerNode::ControllerNode(Controller& controller, LcmBus& bus,
                               const ControllerNodeOptions& options)
    : controller_(controller), bus_(bus), options_(options) {
  period_us_.assign(kWindow, 0);
  compute_us_.assign(kWindow, 0);
  subs_.push_back(bus_.subscribe<robot_state_t>(
      "ROBOT_STATE", [this](const robot_state_t& m, int64_t) { on_state(m); }));
  // Only the newest state matters, but every datagram must be seen to be counted: the tick
  // drains the queue.
  subs_.back().set_queue_capacity(200);
  subs_.push_back(bus_.subscribe<policy_select_t>(
      "POLICY_SELECT", [this](const policy_select_t& m, int64_t) { on_select(m); }));
  subs_.back().set_queue_capacity(200);  // a hostile burst is counted, not lost in LCM's queue
  subs_.push_back(bus_.subscribe_raw("EVOLOCO_ARCHIVE",
                                     [this](const lcm::ReceiveBuffer& rb) { on_archive(rb); }));
  subs_.back().set_queue_capacity(2);
}

namespace {
bool finite_values(const robot_state_t& s) {
  for (const auto* v : {&s.q, &s.qd, &s.tau}) {
    for (const double x : *v) {
      if (!std::isfinite(x)) return false;
    }
  }
  for (const double* a : {s.base_pos_world, s.base_linvel_world, s.base_angvel_body}) {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(a[i])) return false;
    }
  }
  for (const double x : s.base_quat_world) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}
// States behind the newest one in a row after which the robot is taken to have restarted.
constexpr int kRestartAfterStatesBehind = 50;
}  // namespace

void ControllerNode::on_state(const robot_state_t& msg) {
  if (!finite_values(msg)) {
    ++states_nonfinite_;
    return;
  }
  // A state older than the newest is a replay or a reordered datagram; a re-sent one (same seq,
  // lockstep) is answered again. A robot that restarted counts from 0: after a run of older
  // states and no newer one, follow it.
  if (have_state_ && msg.seq < state_.seq) {
    if (++states_behind_ < kRestartAfterStatesBehind) {
      ++states_out_of_order_;
      return;
    }
    std::fprintf(stderr,
                 "evoloco-controller: robot state seq went back from %lld to %lld for %d "
                 "states: the robot restarted, following it\n",
                 static_cast<long long>(state_.seq), static_cast<long long>(msg.seq),
                 kRestartAfterStatesBehind);
  }
  states_behind_ = 0;
  state_ = msg;  // same sizes every time: the vectors keep their storage
  have_state_ = fresh_state_ = true;
  state_recv_ns_ = monotonic_ns();
  if (first_state_ns_ < 0) first_state_ns_ = state_recv_ns_;
}

void ControllerNode::on_select(const policy_select_t& msg) {
  if (!controller_.request(msg)) {
    std::fprintf(stderr, "evoloco-controller: %s\n", controller_.status().refusal_text.c_str());
  }
  publish_status(wall_utime());
}

void ControllerNode::on_archive(const lcm::ReceiveBuffer& rb) {
  try {
    const archive_t a = decode_archive(rb.data, rb.data_size, "EVOLOCO_ARCHIVE message");
    if (controller_.archive() && controller_.archive()->archive_id == a.archive_id) return;
    controller_.set_archive(a);
    std::fprintf(stderr, "evoloco-controller: archive %s from the bus (%s)\n", a.archive_id.c_str(),
                 a.gait.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evoloco-controller: archive from the bus ignored: %s\n", e.what());
  }
}

template <class Msg>
void ControllerNode::publish(const char* channel, const Msg& msg) {
  bus_.publish(channel, msg);  // signs ROBOT_COMMAND when the bus has a key
}

void ControllerNode::record_timing(int64_t period_ns, int64_t compute_ns) {
  period_us_[window_n_ % kWindow] = period_ns * 1e-3;
  compute_us_[window_n_ % kWindow] = compute_ns * 1e-3;
  ++window_n_;
}

void ControllerNode::publish_status(int64_t now_us) {
  controller_status_t& s = controller_.status();
  s.utime = now_us;
  ++s.seq;
  const size_t n = std::min(window_n_, kWindow);
  if (n > 0) {
    double psum = 0, pmax = 0, csum = 0, cmax = 0;
    for (size_t i = 0; i < n; ++i) {
      psum += period_us_[i];
      pmax = std::max(pmax, period_us_[i]);
      csum += compute_us_[i];
      cmax = std::max(cmax, compute_us_[i]);
    }
    s.period_mean_us = psum / n;
    s.period_max_us = pmax;
    s.compute_mean_us = csum / n;
    s.compute_max_us = cmax;
    // p99 of |period - nominal|: a partial sort of a copy (status rate, not the control rate).
    std::vector<double> jitter(period_us_.begin(), period_us_.begin() + n);
    const double nominal = psum / n;
    for (double& j : jitter) j = std::abs(j - nominal);
    const size_t k = static_cast<size_t>(0.99 * (n - 1));
    std::nth_element(jitter.begin(), jitter.begin() + k, jitter.end());
    s.jitter_p99_us = jitter[k];
  }
  s.ticks = ticks_;
  s.overruns = overruns_;
  s.state_age_ms = state_age_ms_;
  s.dropped_undecodable = bus_.decode_errors();
  s.dropped_auth = bus_.auth_errors();
  s.dropped_invalid = states_nonfinite_ + states_out_of_order_;
  s.drop_text = drop_text();
  publish("CONTROLLER_STATUS", s);
}

std::string ControllerNode::drop_text() const {
  std::string text = bus_.drop_text();
  if (states_nonfinite_ || states_out_of_order_) {
    if (!text.empty()) text += "; ";
    text += "ROBOT_STATE (decoded) nonfinite " + std::to_string(states_nonfinite_) +
            ", behind the newest " + std::to_string(states_out_of_order_);
  }
  return text;
}

int ControllerNode::run(const volatile std::sig_atomic_t& stop) {
  const bool lockstep = options_.mode == ControllerNodeOptions::Mode::kLockstep;
  const int64_t timeout_ns = static_cast<int64_t>(
      (lockstep ? options_.lockstep_state_timeout_s : options_.state_timeout_s) * 1e9);
  const int64_t status_ns = static_cast<int64_t>(1e9 / options_.status_rate_hz);
  const int64_t start_ns = monotonic_ns();
  int64_t last_tick_ns = start_ns;
  int64_t last_state_ns = start_ns;
  RateLoop loop(controller_.params().dt_s);
  while (!stop) {
    const int64_t now0 = monotonic_ns();
    if (options_.duration_s > 0 && now0 - start_ns > options_.duration_s * 1e9) break;
    bool tick_now = false;
    const bool triggered = options_.mode == ControllerNodeOptions::Mode::kStateTriggered;
    if (lockstep || triggered) {
      // Wait for a state; the timeout keeps status and stale detection alive. Triggered: wake
      // by the watchdog deadline at the latest, so a silent robot is damped on time.
      int64_t wait_ms = std::clamp<int64_t>(timeout_ns / 1'000'000, 1, 100);
      if (triggered && have_state_) {
        wait_ms =
            std::clamp<int64_t>((last_state_ns + timeout_ns - now0) / 1'000'000 + 1, 1, wait_ms);
      }
      const int64_t status_wait_ms = std::max<int64_t>(1, status_ns / 1'000'000);
      bus_.handle_timeout_ms(static_cast<int>(std::min(wait_ms, status_wait_ms)));
      while (bus_.handle_timeout_ms(0) > 0) {
      }
      tick_now = fresh_state_;
      if (lockstep && fresh_state_ && answered_seq_ >= 0 && state_.seq <= answered_seq_ &&
          state_.seq > answered_seq_ - kLateWindow) {
        // The robot re-sent a state it has no answer to (ours was lost): the same answer again.
        // An older one is a late duplicate: nothing to answer.
        if (state_.seq == answered_seq_) {
          controller_.resend();
          publish_command();
          ++lockstep_resends_;
        } else {
          ++lockstep_late_;
        }
        last_state_ns = state_recv_ns_;
        fresh_state_ = tick_now = false;
      }
      // Stale only once a robot has spoken: start-up order of the processes does not matter.
      if (!tick_now && have_state_ && monotonic_ns() - last_state_ns > timeout_ns) {
        controller_.tick_stale("no robot state for " +
                               std::to_string((monotonic_ns() - last_state_ns) / 1'000'000) +
                               " ms");
        publish_command();
      }
    } else {
      while (bus_.handle_timeout_ms(0) > 0) {  // drain everything that arrived
      }
      tick_now = true;
    }
    if (fresh_state_) last_state_ns = state_recv_ns_;
    if (tick_now) {
      const int64_t t0 = monotonic_ns();
      if (!have_state_) {
        // Nothing to answer yet.
      } else if (t0 - last_state_ns > timeout_ns) {
        controller_.tick_stale("no robot state for " +
                               std::to_string((t0 - last_state_ns) / 1'000'000) + " ms");
        publish_command();
      } else {
        controller_.tick(state_);
        publish_command();
        answered_seq_ = state_.seq;
      }
      int64_t skipped = 0;
      if (triggered && fresh_state_) {
        // States that arrived but were never answered (coalesced while busy, or lost).
        if (last_ticked_seq_ >= 0 && state_.seq > last_ticked_seq_ + 1) {
          skipped = state_.seq - last_ticked_seq_ - 1;
        }
        last_ticked_seq_ = state_.seq;
        overruns_ += skipped;
      }
      fresh_state_ = false;
      const int64_t t1 = monotonic_ns();
      state_age_ms_ = (t1 - last_state_ns) * 1e-6;
      record_timing(t0 - last_tick_ns, t1 - t0);
      if (first_state_ns_ >= 0 && t0 - first_state_ns_ >= options_.timing_warmup_s * 1e9) {
        if (times_.first_tick_ns < 0) {
          times_.first_tick_ns = t0;
        } else {  // the first recorded tick has no recorded predecessor
          times_.period.add_ns(t0 - last_tick_ns);
          times_.lateness.add_ns(triggered ? t0 - state_recv_ns_ : loop.last_lateness_ns());
        }
        times_.overruns += skipped;
        times_.compute.add_ns(t1 - t0);
        times_.last_tick_ns = t0;
      }
      last_tick_ns = t0;
      ++ticks_;
      if (options_.reference_every > 0 && ticks_ % options_.reference_every == 0 &&
          controller_.mode() == controller_status_t::MODE_WALK) {
        publish("SRBD_REFERENCE", controller_.reference_message());
      }
    }
    const int64_t now = monotonic_ns();
    if (controller_.mode() != last_mode_ || now - last_status_ns_ > status_ns) {
      if (controller_.mode() != last_mode_) {
        static const char* names[] = {"idle", "stand-up", "stand", "walk", "stop", "damp"};
        const int m = controller_.mode();
        std::fprintf(stderr, "evoloco-controller: mode %s%s%s%s\n",
                     m >= 0 && m < 6 ? names[m] : "?",
                     m == controller_status_t::MODE_WALK
                         ? (" (cell " + std::to_string(controller_.active_cell()) + ")").c_str()
                         : "",
                     controller_.status().faults ? ": " : "",
                     controller_.status().faults ? controller_.status().fault_text.c_str() : "");
      }
      last_mode_ = controller_.mode();
      last_status_ns_ = now;
      publish_status(wall_utime());
    }
    if (options_.mode == ControllerNodeOptions::Mode::kRealTime) {
      const int64_t skipped = loop.wait();
      overruns_ += skipped;
      if (times_.first_tick_ns >= 0) times_.overruns += skipped;
    }
  }
  publish_status(wall_utime());
  return 0;
}

double TickTimes::rate_hz() const {
  if (ticks() < 2 || last_tick_ns <= first_tick_ns) return 0;
  return (ticks() - 1) * 1e9 / static_cast<double>(last_tick_ns - first_tick_ns);
}

std::string TickTimes::report_text() const {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(3);
  o << "ticks " << ticks() << "\n"
    << "span_s " << (ticks() > 1 ? (last_tick_ns - first_tick_ns) * 1e-9 : 0.0) << "\n"
    << "rate_hz " << rate_hz() << "\n"
    << "overruns " << overruns << "\n";
  const auto hist = [&](const char* name, const TickHistogram& h) {
    o << name << ".count " << h.count() << "\n"
      << name << ".mean " << h.mean_us() << "\n"
      << name << ".p50 " << h.percentile_us(0.50) << "\n"
      << name << ".p99 " << h.percentile_us(0.99) << "\n"
      << name << ".max " << h.max_us() << "\n"
      << name << ".min " << h.min_us() << "\n";
  };
  hist("period_us", period);
  hist("compute_us", compute);
  hist("lateness_us", lateness);
  return o.str();
}

std::string TickTimes::summary() const {
  char line[320];
  std::snprintf(line, sizeof line,
                "%lld ticks at %.2f Hz, %lld overruns; period p50/p99/max %.0f/%.0f/%.0f us, "
                "compute %.0f/%.0f/%.0f us, wake-up lateness %.0f/%.0f/%.0f us",
                static_cast<long long>(ticks()), rate_hz(), static_cast<long long>(overruns),
                period.percentile_us(0.5), period.percentile_us(0.99), period.max_us(),
                compute.percentile_us(0.5), compute.percentile_us(0.99), compute.max_us(),
                lateness.percentile_us(0.5), lateness.percentile_us(0.99), lateness.max_us());
  return line;
}

void ControllerNode::publish_command() {
  command_ = controller_.command();  // same sizes every tick: no allocation
  command_.utime = wall_utime();
  publish("ROBOT_COMMAND", command_);
}

}  // namespace evoloco
