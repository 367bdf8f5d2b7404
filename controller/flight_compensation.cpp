#include "controller/flight_compensation.h"

#include <algorithm>

#include "controller/wbik.h"

namespace evoloco {

void FlightCompensation::reset(double stance_s, double flight_s) {
  in_flight_ = false;
  seen_touchdown_ = false;
  touchdown_t_s_ = liftoff_t_s_ = 0;
  liftoff_rate_error_.setZero();
  stance_s_ = stance_s;
  flight_s_ = flight_s;
  learnt_.setZero();
  lean_.setZero();
  lean_rate_.setZero();
}

void FlightCompensation::update(double t_s, bool plan_flight, const Eigen::Matrix3d& plan_rot_world,
                                const Eigen::Matrix3d& measured_rot_world,
                                const Eigen::Vector3d& plan_angvel_world,
                                const Eigen::Vector3d& measured_angvel_body) {
  if (!enabled()) return;
  if (plan_flight && !in_flight_) {  // lift-off
    plan_liftoff_ = plan_rot_world;
    measured_liftoff_ = measured_rot_world;
    liftoff_rate_error_ = measured_rot_world * measured_angvel_body - plan_angvel_world;
    liftoff_t_s_ = t_s;
  } else if (!plan_flight && in_flight_) {  // touch-down: what did this flight turn?
    const Eigen::Matrix3d turned_measured = measured_rot_world * measured_liftoff_.transpose();
    const Eigen::Matrix3d turned_plan = plan_rot_world * plan_liftoff_.transpose();
    const Eigen::Vector3d turned = rotation_log(turned_measured * turned_plan.transpose());
    if (params_.from_liftoff_rate) {
      // What the legs turned; the compensation moves a gain's fraction of the way to its
      // opposite (with the asked rate delivered exactly, the same step as the integral law).
      const Eigen::Vector3d legs = turned - liftoff_rate_error_ * (t_s - liftoff_t_s_);
      learnt_ += params_.gain * (-legs - learnt_);
    } else {
      learnt_ -= params_.gain * turned;  // integral: what is still turned is asked next time
    }
    const double n = learnt_.norm();
    if (n > params_.max_rad) learnt_ *= params_.max_rad / n;
    touchdown_t_s_ = t_s;
    seen_touchdown_ = true;
  }
  in_flight_ = plan_flight;
  // The lean: none but over the lean_s before the planned lift-off, where it is
  // -rate tau g(s), s = (t_liftoff - t) / tau, g(s) = s (1 - s)^2: zero and flat at its start,
  // zero at lift-off with the rate learnt / flight_s (g'(0) = 1).
  lean_.setZero();
  lean_rate_.setZero();
  const double tau = std::min(params_.lean_s, stance_s_);
  if (!plan_flight && seen_touchdown_ && tau > 0 && flight_s_ > 0) {
    const double s = (touchdown_t_s_ + stance_s_ - t_s) / tau;
    if (s > 0 && s < 1) {
      const Eigen::Vector3d rate = learnt_ / flight_s_;
      lean_ = -rate * tau * s * (1 - s) * (1 - s);
      lean_rate_ = rate * ((1 - s) * (1 - s) - 2 * s * (1 - s));
    }
  }
}

void lean_plan(const ReferenceSample& plan, const Eigen::Vector3d& lean_world,
               const Eigen::Vector3d& lean_rate_world, ReferenceSample& leaned) {
  leaned = plan;
  if (lean_world.isZero(0) && lean_rate_world.isZero(0)) return;  // exactly the plan
  const Eigen::Matrix3d turn = rotation_exp(lean_world);
  const Eigen::Vector3d& com = plan.com_pos_world;
  leaned.base_rot_world = turn * plan.base_rot_world;
  leaned.base_pos_world = com + turn * (plan.base_pos_world - com);
  leaned.base_angvel_world = plan.base_angvel_world + lean_rate_world;
  // The trunk origin turns about the COM: the COM's velocity stays the plan's.
  leaned.base_linvel_world =
      plan.base_linvel_world + lean_rate_world.cross(leaned.base_pos_world - com);
}

}  // namespace evoloco
