#pragma once
// The simulated robot behind the hardware contract, without LCM: validates joint commands,
// applies joint impedance with torque limits, a command watchdog (damping), external pushes and
// fall detection, and produces robot_state_t.
//
//   Simulator sim(RobotModel::load("config/robots/anymal.ini"), SimulatorParams{});
//   sim.reset();                                   // nominal stance, feet on the ground
//   const auto& s = sim.state();                   // state k (s.seq == k)
//   cmd.state_seq = s.seq;  sim.set_command(cmd);  // accepted or a reason
//   sim.step();                                    // -> state k + 1
//
// The watchdog clock is simulated time unless the caller passes its own clock (us) to
// set_command and step (the real-time process passes CLOCK_MONOTONIC).
#include <evoloco/joint_command_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <Eigen/Dense>

#include <cstdint>
#include <optional>

#include "core/robot/robot_model.h"
#include "simulator/ode_world.h"

namespace evoloco {

struct SimulatorParams {
  WorldParams world;
  double watchdog_s = 0.020;       // s without an accepted command -> damping
  double damping_kd = 2.0;         // N m s/rad, damping mode: tau = -kd qd
  int64_t max_state_age = 10;      // a command answering a state older than newest - this is stale
  double fall_tilt_rad = 1.0;      // rad, trunk z axis from vertical beyond this: fallen
  double start_clearance_m = 0.0;  // m, feet above the ground at reset()
};

enum class CommandVerdict { kAccepted, kWrongSize, kNonFinite, kBadGain, kOutOfOrder, kStale };
const char* to_string(CommandVerdict verdict);

class Simulator {
 public:
  Simulator(RobotModel robot, const SimulatorParams& params);

  // Nominal stance, trunk upright at the nominal base height (+ start clearance).
  void reset();
  // Trunk frame at base_pose_world, joints at q (rad); zero velocities. Clears the command (the
  // robot is in damping until the next accepted command) and the fall flag. The reset pose is a
  // new state: seq + 1 (simulated time does not change).
  void reset(const Eigen::Isometry3d& base_pose_world, const Eigen::VectorXd& q);

  // Validates a command against the newest state; an accepted command is applied from the next
  // step on, a rejected one is counted in the state and never applied.
  CommandVerdict set_command(const joint_command_t& command);
  CommandVerdict set_command(const joint_command_t& command, int64_t clock_us);

  // Force (N, world) at the trunk COM for duration_s of simulated time, replacing any push.
  void push(const Eigen::Vector3d& force_world, double duration_s);

  // One physics step; the state becomes seq + 1.
  void step();
  void step(int64_t clock_us);

  // The newest state (seq counts steps since construction; utime is simulated time).
  const robot_state_t& state() const { return state_; }
  // Same state with flags the caller owns (e.g. FLAG_PAUSED) added: the process uses it.
  robot_state_t& mutable_state() { return state_; }
  int64_t seq() const { return state_.seq; }
  double time_s() const { return world_.time_s(); }
  bool watchdog_tripped() const { return (state_.flags & robot_state_t::FLAG_WATCHDOG) != 0; }
  bool fallen() const { return fallen_; }

  const RobotModel& robot() const { return robot_; }
  const SimulatorParams& params() const { return params_; }
  OdeWorld& world() { return world_; }
  const OdeWorld& world() const { return world_; }

 private:
  int64_t sim_clock_us() const;
  CommandVerdict validate(const joint_command_t& command) const;
  void reject(CommandVerdict verdict, const joint_command_t& command);
  void compute_torques(int64_t clock_us);
  void update_state();

  const RobotModel robot_;
  const SimulatorParams params_;
  OdeWorld world_;
  const int n_;
  robot_state_t state_;

  // The command in force (copied into fixed-size storage: no allocation per command).
  bool have_command_ = false;
  int8_t command_mode_ = joint_command_t::MODE_DAMPING;
  int64_t command_clock_us_ = 0;
  int64_t last_seq_ = -1;  // newest accepted command seq (out-of-order check)
  Eigen::VectorXd tau_ff_, q_des_, qd_des_, kp_, kd_;

  Eigen::VectorXd q_, qd_, tau_;
  Eigen::Vector3d push_force_world_ = Eigen::Vector3d::Zero();
  double push_until_s_ = 0;
  bool torque_clamped_ = false;
  bool fallen_ = false;
};

}  // namespace evoloco
