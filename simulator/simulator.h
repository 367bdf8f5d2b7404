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
#include <random>
#include <vector>

#include "core/robot/robot_model.h"
#include "simulator/ode_world.h"

namespace evoloco {

// Noise on the published state, as an IMU, joint encoders and a state estimator would add it:
// white Gaussian, independent per sample and axis, drawn from `seed`. 0 standard deviation: none.
struct SensorNoise {
  uint64_t seed = 1;
  double joint_pos_std_rad = 0;      // encoder
  double joint_vel_std_rad_s = 0;    // encoder velocity (differenced)
  double base_pos_std_m = 0;         // state estimator position
  double base_vel_std_m_s = 0;       // state estimator velocity
  double base_rot_std_rad = 0;       // IMU orientation, rotation vector per axis (body frame)
  double base_angvel_std_rad_s = 0;  // IMU gyroscope
  bool any() const {
    return joint_pos_std_rad > 0 || joint_vel_std_rad_s > 0 || base_pos_std_m > 0 ||
           base_vel_std_m_s > 0 || base_rot_std_rad > 0 || base_angvel_std_rad_s > 0;
  }
};

// The link between the robot and its controller: the state arrives late, commands get lost.
struct LinkParams {
  int state_delay_steps = 0;  // the published state is this many physics steps old
  double command_loss = 0;    // probability that a command never reaches the robot
  uint64_t seed = 1;          // of the losses
};

struct SimulatorParams {
  WorldParams world;
  SensorNoise sensor;
  LinkParams link;
  double watchdog_s = 0.020;       // s without an accepted command -> damping
  double damping_kd = 2.0;         // N m s/rad, damping mode: tau = -kd qd
  int64_t max_state_age = 10;      // a command answering a state older than newest - this is stale
  double fall_tilt_rad = 1.0;      // rad, trunk z axis from vertical beyond this: fallen
  double start_clearance_m = 0.0;  // m, feet above the ground at reset()
};

// kLost: dropped by the link (LinkParams::command_loss) before it reached the robot; not counted.
enum class CommandVerdict {
  kAccepted,
  kWrongSize,
  kNonFinite,
  kBadGain,
  kOutOfOrder,
  kStale,
  kLost
};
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
  // The same with the force given in the heading frame (x forward along the trunk's heading,
  // y to its left, z up), rotated into the world at the trunk's yaw now.
  void push_heading(const Eigen::Vector3d& force_heading, double duration_s);

  // One physics step; the state becomes seq + 1.
  void step();
  void step(int64_t clock_us);

  // The state as published, what a controller sees: the newest one, or with link.state_delay
  // the one that many steps older, with the sensor noise (seq counts steps since
  // construction; utime is simulated time at the measurement).
  const robot_state_t& state() const { return published_ < 0 ? state_ : ring_[published_]; }
  // Same state with flags the caller owns (e.g. FLAG_PAUSED) added: the process uses it.
  robot_state_t& mutable_state() { return published_ < 0 ? state_ : ring_[published_]; }
  int64_t seq() const { return state().seq; }
  // The true newest state (no noise, no delay): what the evaluation of a run compares with.
  const robot_state_t& true_state() const { return state_; }
  double time_s() const { return world_.time_s(); }
  bool watchdog_tripped() const { return (state_.flags & robot_state_t::FLAG_WATCHDOG) != 0; }
  bool fallen() const { return fallen_; }
  /// The trunk came down nearly level while damped (a sit-down, not a fall); cleared by reset.
  bool sat_down() const { return sat_down_; }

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
  // Fills the published state (noise, delay) from state_; `restart` after a reset.
  void measure(bool restart);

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
  bool sat_down_ = false;

  // Measurement and link (only used when noise or a delay is configured).
  std::mt19937_64 sensor_rng_, link_rng_;
  std::vector<robot_state_t> ring_;  // the last state_delay_steps + 1 measured states
  int ring_head_ = 0;                // newest
  int published_ = -1;               // index in ring_; -1: state_ itself
};

}  // namespace evoloco
