#include "tools/mission/robots.h"

#include <evoloco/policy_select_t.hpp>
#include <evoloco/sim_control_t.hpp>

#include <chrono>
#include <cmath>
#include <thread>

namespace evoloco {

InProcessRobot::InProcessRobot(const RobotModel& robot, const SimulatorParams& sim_params,
                               const ControllerParams& ctrl_params, const archive_t& archive)
    : sim_(robot, sim_params),
      ctrl_(robot, ctrl_params),
      dt_s_(ctrl_params.dt_s),
      physics_per_tick_(
          std::max(1, static_cast<int>(std::lround(ctrl_params.dt_s / sim_params.world.dt_s)))) {
  sim_.reset();
  ctrl_.set_archive(archive);
}

void InProcessRobot::request(const policy_select_t& r) {
  ctrl_.request(r);
}

bool InProcessRobot::advance(double dt_s) {
  const long long n = std::max(1LL, std::llround(dt_s / dt_s_));
  for (long long i = 0; i < n; ++i) {
    sim_.set_command(ctrl_.tick(sim_.state()));
    for (int s = 0; s < physics_per_tick_; ++s) sim_.step();
    ++ticks_;
  }
  return true;
}

Eigen::Vector3d InProcessRobot::trunk_world() const {
  return base_pose_of(sim_.true_state()).pos_world;
}

double InProcessRobot::trunk_yaw_rad() const {
  const Eigen::Matrix3d R = base_pose_of(sim_.true_state()).rot_world;
  return std::atan2(R(1, 0), R(0, 0));
}

std::string InProcessRobot::status_text() const {
  const controller_status_t& s = ctrl_.status();
  if (!s.refusal_text.empty()) return s.refusal_text;
  return sim_.fallen() ? "the robot fell" + (s.fault_text.empty() ? "" : " (" + s.fault_text + ")")
                       : s.fault_text;
}

bool InProcessRobot::reset() {
  sim_.reset();
  return true;
}

LiveRobot::LiveRobot(LcmBus& bus, double wait_s) : bus_(bus) {
  subs_.push_back(
      bus_.subscribe<robot_state_t>("ROBOT_STATE", [this](const robot_state_t& m, int64_t) {
        if (have_state_ && m.seq < state_.seq && m.seq > state_.seq - 100) return;  // late
        state_ = m;
        have_state_ = true;
        time_s_ = m.utime * 1e-6;
      }));
  subs_.push_back(bus_.subscribe<controller_status_t>(
      "CONTROLLER_STATUS", [this](const controller_status_t& m, int64_t) {
        status_ = m;
        have_status_ = true;
      }));
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while ((!have_state_ || !have_status_) && std::chrono::steady_clock::now() < until)
    bus_.handle_timeout_ms(50);
  if (!have_state_ || !have_status_) {
    throw std::runtime_error(std::string("no ") +
                             (have_state_ ? "CONTROLLER_STATUS" : "ROBOT_STATE") + " within " +
                             std::to_string(wait_s) + " s: is the stack running?");
  }
}

void LiveRobot::request(const policy_select_t& r) {
  policy_select_t m = r;
  for (int i = 0; i < 3; ++i) {  // UDP multicast may drop one; requests are idempotent
    m.seq = seq_++;
    m.utime = wall_utime();
    bus_.publish("POLICY_SELECT", m);
    pump(0.02);
  }
}

bool LiveRobot::pump(double wall_timeout_s) {
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(wall_timeout_s);
  do {
    bus_.handle_timeout_ms(5);
  } while (std::chrono::steady_clock::now() < until);
  return true;
}

bool LiveRobot::advance(double dt_s) {
  // Robot time: wait until the robot's clock moved on by dt_s (or 5 s of silence).
  const double target = time_s_ + dt_s;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (time_s_ < target - 1e-6) {
    bus_.handle_timeout_ms(20);
    if (std::chrono::steady_clock::now() > give_up) {
      error_text = "no ROBOT_STATE for 5 s";
      return false;
    }
  }
  return true;
}

Eigen::Vector3d LiveRobot::trunk_world() const {
  return {state_.base_pos_world[0], state_.base_pos_world[1], state_.base_pos_world[2]};
}

double LiveRobot::trunk_yaw_rad() const {
  const Eigen::Quaterniond q(state_.base_quat_world[0], state_.base_quat_world[1],
                             state_.base_quat_world[2], state_.base_quat_world[3]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

std::string LiveRobot::status_text() const {
  if (!status_.refusal_text.empty()) return status_.refusal_text;
  return fallen() ? "the robot fell" +
                        (status_.fault_text.empty() ? "" : " (" + status_.fault_text + ")")
                  : status_.fault_text;
}

bool LiveRobot::reset() {
  sim_control_t c{};
  c.command = sim_control_t::COMMAND_RESET;
  c.num_joints = 0;
  c.utime = wall_utime();
  c.seq = seq_++;
  bus_.publish("SIM_CONTROL", c);
  // Until a state arrives that no longer reports the fall.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (fallen() && std::chrono::steady_clock::now() < until) bus_.handle_timeout_ms(20);
  return !fallen();
}

}  // namespace evoloco
