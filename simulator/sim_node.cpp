#include "simulator/sim_node.h"

#include "core/timing/monotonic_clock.h"

#include <poll.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>

namespace evoloco {

namespace {
constexpr const char* kProgram = "evoloco-simulator";

timespec to_timespec(int64_t ns) {
  return {static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
}
}  // namespace

SimNode::SimNode(Simulator& sim, LcmBus& bus, const NodeOptions& options)
    : sim_(sim), bus_(bus), options_(options) {
  command_sub_ = bus_.subscribe<joint_command_t>(
      "ROBOT_COMMAND", [this](const joint_command_t& msg, int64_t) { on_command(msg); });
  command_sub_.set_queue_capacity(200);  // counted, not lost in LCM's queue, under a burst
  control_sub_ = bus_.subscribe<sim_control_t>(
      "SIM_CONTROL", [this](const sim_control_t& msg, int64_t) { on_control(msg); });
  control_sub_.set_queue_capacity(100);  // a burst of hostile datagrams is counted, not lost
}

void SimNode::on_command(const joint_command_t& cmd) {
  ++commands_;
  if (options_.mode == NodeOptions::Mode::kLockstep && cmd.state_seq != awaited_seq_) {
    // A late or duplicated answer to a state already stepped past: applying it would replace
    // the answer to the awaited state and make the run depend on the network.
    ++late_answers_;
    return;
  }
  const CommandVerdict v = options_.mode == NodeOptions::Mode::kRealTime
                               ? sim_.set_command(cmd, monotonic_ns() / 1000)
                               : sim_.set_command(cmd);
  if (v == CommandVerdict::kAccepted) ++accepted_;
  if (cmd.state_seq == awaited_seq_) answered_ = true;
}

namespace {
bool finite_control(const sim_control_t& m) {
  bool ok = std::isfinite(m.push_duration_s);
  for (const double x : m.push_force_world) ok = ok && std::isfinite(x);
  for (const double x : m.base_pos_world) ok = ok && std::isfinite(x);
  for (const double x : m.base_quat_world) ok = ok && std::isfinite(x);
  for (const double x : m.q) ok = ok && std::isfinite(x);
  return ok;
}
}  // namespace

void SimNode::on_control(const sim_control_t& msg) {
  if (!finite_control(msg)) {
    ++controls_nonfinite_;
    return;
  }
  switch (msg.command) {
    case sim_control_t::COMMAND_RESET: {
      const int n = sim_.robot().num_joints();
      if (msg.num_joints != 0 && msg.num_joints != n) {
        std::fprintf(stderr,
                     "%s: SIM_CONTROL reset ignored: %d joint positions, the robot has %d\n",
                     kProgram, msg.num_joints, n);
        return;
      }
      const bool nominal_pose =
          msg.base_pos_world[0] == 0 && msg.base_pos_world[1] == 0 && msg.base_pos_world[2] == 0;
      if (nominal_pose && msg.num_joints == 0) {
        sim_.reset();
      } else {
        Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
        base.translation() << msg.base_pos_world[0], msg.base_pos_world[1], msg.base_pos_world[2];
        if (nominal_pose) {
          base.translation().z() =
              sim_.robot().srbd_parameters().base_height + sim_.params().start_clearance_m;
        }
        const Eigen::Quaterniond q(msg.base_quat_world[0], msg.base_quat_world[1],
                                   msg.base_quat_world[2], msg.base_quat_world[3]);
        if (q.norm() > 1e-9) base.linear() = q.normalized().toRotationMatrix();
        Eigen::VectorXd joints = sim_.robot().nominal_q();
        for (int i = 0; i < msg.num_joints; ++i) joints[i] = msg.q[i];
        sim_.reset(base, joints);
      }
      reset_requested_ = true;
      break;
    }
    case sim_control_t::COMMAND_PAUSE:
      paused_ = true;
      break;
    case sim_control_t::COMMAND_RESUME:
      paused_ = false;
      break;
    case sim_control_t::COMMAND_PUSH:
      sim_.push({msg.push_force_world[0], msg.push_force_world[1], msg.push_force_world[2]},
                msg.push_duration_s);
      break;
    default:
      std::fprintf(stderr, "%s: SIM_CONTROL command %d unknown, ignored\n", kProgram, msg.command);
  }
}

void SimNode::publish_state() {
  robot_state_t& s = sim_.mutable_state();
  // Commands dropped before they reached the simulator: by the decode path and by the
  // authentication checks on the bus.
  const ChannelCounts c = bus_.counts("ROBOT_COMMAND");
  s.rejected_undecodable = static_cast<int32_t>(c.decode.dropped());
  s.rejected_unauthenticated = static_cast<int32_t>(c.unauthenticated);
  s.rejected_bad_mac = static_cast<int32_t>(c.bad_mac);
  s.rejected_replayed = static_cast<int32_t>(c.replayed);
  if (c.dropped() > reported_drops_) {
    // As for a command the simulator rejects itself: flagged until the next accepted one.
    reported_drops_ = c.dropped();
    s.flags |= robot_state_t::FLAG_CMD_REJECTED;
    s.reject_text = bus_.last_auth_refusal().empty() || c.auth_dropped() == 0
                        ? "ROBOT_COMMAND dropped undecoded: " + c.decode.text()
                        : bus_.last_auth_refusal();
  }
  if (paused_) {
    s.flags |= robot_state_t::FLAG_PAUSED;
  } else {
    s.flags &= ~robot_state_t::FLAG_PAUSED;
  }
  bus_.publish("ROBOT_STATE", s);
  ++published_;
}

void SimNode::step_once(int64_t clock_us) {
  if (!push_done_ && options_.push_at_s >= 0 && sim_.time_s() >= options_.push_at_s - 1e-9) {
    if (options_.push_heading_frame) {
      sim_.push_heading(options_.push_force_world, options_.push_duration_s);
    } else {
      sim_.push(options_.push_force_world, options_.push_duration_s);
    }
    push_done_ = true;
  }
  if (clock_us < 0) {
    sim_.step();  // watchdog on simulated time
  } else {
    sim_.step(clock_us);
  }
  ++steps_;
}

void SimNode::drain() {
  while (bus_.handle_timeout_ms(0) > 0) {
  }
}

bool SimNode::finished() const {
  return options_.duration_s > 0 &&
         static_cast<double>(steps_) * sim_.world().params().dt_s >= options_.duration_s - 1e-9;
}

void SimNode::report(const char* when) const {
  const double wall_s = static_cast<double>(monotonic_ns() - start_wall_ns_) * 1e-9;
  const double sim_s = sim_.time_s() - start_sim_s_;
  const auto& s = sim_.state();
  std::fprintf(stderr,
               "%s: %s: %s mode, %lld steps, sim %.3f s in wall %.3f s, real-time factor %.3f, "
               "late steps %lld (max %.3f ms late), skipped periods %lld; commands %lld "
               "(%lld accepted; rejected stale %d, out of order %d, non-finite %d, size %d, "
               "gains %d); watchdog %s%s%s\n",
               kProgram, when,
               options_.mode == NodeOptions::Mode::kRealTime ? "real-time" : "lockstep",
               static_cast<long long>(steps_), sim_s, wall_s, wall_s > 0 ? sim_s / wall_s : 0.0,
               static_cast<long long>(late_steps_), static_cast<double>(max_late_ns_) * 1e-6,
               static_cast<long long>(skipped_periods_), static_cast<long long>(commands_),
               static_cast<long long>(accepted_), s.rejected_stale, s.rejected_out_of_order,
               s.rejected_nonfinite, s.rejected_size, s.rejected_gains,
               sim_.watchdog_tripped() ? "tripped" : "ok",
               sim_.fallen() ? ", FALLEN" : (sim_.sat_down() ? ", sat down in damping" : ""),
               options_.mode == NodeOptions::Mode::kLockstep
                   ? ("; lockstep: " + std::to_string(resends_) + " states re-sent, " +
                      std::to_string(late_answers_) + " late answers ignored")
                         .c_str()
                   : "");
  std::string drops = bus_.drop_text();
  if (controls_nonfinite_ > 0) {
    drops += (drops.empty() ? "" : "; ") + std::string("SIM_CONTROL (decoded) nonfinite ") +
             std::to_string(controls_nonfinite_);
  }
  std::fprintf(stderr, "%s: %s: messages dropped before the simulator saw them: %s\n", kProgram,
               when, drops.empty() ? "none" : drops.c_str());
}

int SimNode::run(const volatile std::sig_atomic_t& stop) {
  start_wall_ns_ = monotonic_ns();
  start_sim_s_ = sim_.time_s();
  const int status =
      options_.mode == NodeOptions::Mode::kRealTime ? run_realtime(stop) : run_lockstep(stop);
  report(status == 0 ? "exit" : "exit after error");
  return status;
}

int SimNode::run_realtime(const volatile std::sig_atomic_t& stop) {
  const int64_t period_ns = std::llround(sim_.world().params().dt_s * 1e9);
  const int64_t report_ns = std::llround(options_.report_s * 1e9);
  int64_t next_report = start_wall_ns_ + report_ns;
  int64_t deadline = monotonic_ns() + period_ns;
  publish_state();
  while (!stop && !finished()) {
    const timespec ts = to_timespec(deadline);
    if (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) continue;
    const int64_t now = monotonic_ns();
    const int64_t late = now - deadline;
    max_late_ns_ = std::max(max_late_ns_, late);
    if (late > period_ns) ++late_steps_;
    drain();
    if (!paused_) {
      for (int k = 0; k < options_.publish_every && !finished(); ++k) step_once(now / 1000);
    }
    publish_state();
    deadline += period_ns * options_.publish_every;
    // Skip missed periods instead of bursting to catch up: simulated time falls behind.
    if (now > deadline) {
      const int64_t missed = (now - deadline) / period_ns + 1;
      skipped_periods_ += missed;
      deadline += missed * period_ns;
    }
    if (report_ns > 0 && now >= next_report) {
      report("status");
      next_report += report_ns;
    }
  }
  return 0;
}

int SimNode::run_lockstep(const volatile std::sig_atomic_t& stop) {
  const int64_t resend_ns = int64_t{options_.lockstep_resend_ms} * 1'000'000;
  const int64_t timeout_ns = int64_t{options_.lockstep_timeout_ms} * 1'000'000;
  const auto await_new_state = [&](int64_t now) {
    awaited_seq_ = sim_.seq();
    answered_ = false;
    publish_state();
    return now;
  };
  int64_t now = monotonic_ns();
  int64_t sent_at = await_new_state(now);
  int64_t wait_start = now;
  pollfd pfd{bus_.fileno(), POLLIN, 0};
  while (!stop) {
    const int wait_ms = static_cast<int>(std::clamp<int64_t>(
        (sent_at + resend_ns - monotonic_ns()) / 1'000'000 + 1, 0, options_.lockstep_resend_ms));
    const int ready = poll(&pfd, 1, wait_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready > 0) drain();
    now = monotonic_ns();
    if (reset_requested_) {
      reset_requested_ = false;
      sent_at = wait_start = await_new_state(now);
      continue;
    }
    if (paused_) {
      wait_start = now;  // no timeout while paused
      if (now - sent_at >= resend_ns) {
        publish_state();  // FLAG_PAUSED; an answer already received still counts
        sent_at = now;
      }
      continue;
    }
    if (answered_) {
      for (int k = 0; k < options_.publish_every && !finished(); ++k) step_once(-1);
      if (finished()) {
        publish_state();
        return 0;
      }
      sent_at = wait_start = await_new_state(now);
      continue;
    }
    if (now - wait_start >= timeout_ns) {
      std::fprintf(stderr,
                   "%s: lockstep: no command answering state %lld arrived within %d ms "
                   "(lockstep.timeout_ms) on channel %s\n",
                   kProgram, static_cast<long long>(awaited_seq_), options_.lockstep_timeout_ms,
                   bus_.channel("ROBOT_COMMAND").c_str());
      if (options_.lockstep_exit_on_timeout) return 3;
      wait_start = now;
    }
    if (now - sent_at >= resend_ns) {
      publish_state();  // re-send: a late subscriber or a lost datagram
      sent_at = now;
      ++resends_;
    }
  }
  return 0;
}

}  // namespace evoloco
