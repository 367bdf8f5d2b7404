#pragma once
// Flight compensation for gaits with a flight phase (jump): in flight the trunk turns against
// the legs as they swing to their next footholds (the whole body's angular momentum is
// conserved; the SRBD has massless legs and does not see it). The robot then lands turned from
// the plan, hop after hop, by about the same rotation, and the stance that corrects it
// overshoots. A lean of the trunk at lift-off does not cancel it: it makes the legs swing
// further. So the trunk lifts off on the plan's orientation but turning: with the angular
// momentum that the legs' swing takes back in flight. The rotation is learnt from the flights:
// what each flight turned beyond the plan's (lift-off to touch-down), less what the trunk's
// measured lift-off rate turned it by (or, as first built, the whole rotation by an integral
// law), and asked of the stance before lift-off as a short lean of the plan's trunk that ends
// at lift-off with that rate (docs/controller.md, "Flight compensation"). Fixed-size state;
// nothing is allocated per tick.
#include <Eigen/Dense>

#include "controller/srbd_reference.h"

namespace evoloco {

struct FlightCompensationParams {
  /// The learning gain (0: off, the struct's default; the controller's
  /// track.flight_compensation_gain is 0.7): with from_liftoff_rate, the fraction of the way
  /// to the last flight's figure; without, the fraction of each flight's rotation beyond the
  /// plan's that is added to the compensation.
  double gain = 0;
  /// rad, bound on the rotation compensated per flight.
  double max_rad = 1.0;
  /// s, the lean before lift-off that gives the trunk its rate.
  double lean_s = 0.25;
  /// Learn from what the legs turned: each flight's rotation less what the trunk's measured
  /// lift-off rate (beyond the plan's) turned it by over the flight, so a stance that lifts off
  /// with another rate than the one asked does not teach the law its own error. Off: learn
  /// from the whole rotation beyond the plan's (an integral law on the landing).
  bool from_liftoff_rate = false;
};

class FlightCompensation {
 public:
  explicit FlightCompensation(const FlightCompensationParams& params) : params_(params) {}

  /// At the start of a walk: nothing learnt. `stance_s`, `flight_s`: the gait's stance and
  /// flight durations (s).
  void reset(double stance_s, double flight_s);

  /// One tick, before the plan is tracked. `plan_flight`: no foot of the plan in stance. The
  /// angular velocities (rad/s; the plan's in the world without the lean, the measured one in
  /// the body) are read at lift-off only.
  void update(double t_s, bool plan_flight, const Eigen::Matrix3d& plan_rot_world,
              const Eigen::Matrix3d& measured_rot_world, const Eigen::Vector3d& plan_angvel_world,
              const Eigen::Vector3d& measured_angvel_body);

  /// The lean to apply to the plan's trunk now: a rotation vector (world axes) about the COM,
  /// and its rate (rad/s, world).
  const Eigen::Vector3d& lean_world() const { return lean_; }
  const Eigen::Vector3d& lean_rate_world() const { return lean_rate_; }
  /// The rotation (world, rad) the trunk's lift-off rate turns it by over a flight: minus what
  /// the legs turn it by.
  const Eigen::Vector3d& learnt_world() const { return learnt_; }
  bool enabled() const { return params_.gain > 0; }

 private:
  FlightCompensationParams params_;
  bool in_flight_ = false;
  bool seen_touchdown_ = false;  ///< a touch-down seen: the stance's start time is known
  double touchdown_t_s_ = 0, liftoff_t_s_ = 0;
  double stance_s_ = 0, flight_s_ = 0;  ///< s, the gait's
  Eigen::Matrix3d plan_liftoff_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d measured_liftoff_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d liftoff_rate_error_ = Eigen::Vector3d::Zero();  ///< rad/s, measured - plan
  Eigen::Vector3d learnt_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d lean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d lean_rate_ = Eigen::Vector3d::Zero();
};

/// `plan` with its trunk turned by `lean` (rotation vector, world) about the plan's COM, the
/// lean's rate added to its angular velocity; the feet and their forces are the plan's.
void lean_plan(const ReferenceSample& plan, const Eigen::Vector3d& lean_world,
               const Eigen::Vector3d& lean_rate_world, ReferenceSample& leaned);

}  // namespace evoloco
