#include "controller/wbik.h"

#include <algorithm>
#include <stdexcept>

namespace evoloco {

Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}
}  // namespace

Wbik::Wbik(const RobotModel& robot, const WbikOptions& options)
    : robot_(robot),
      options_(options),
      num_legs_(robot.num_legs()),
      num_joints_(robot.num_joints()) {
  if (num_legs_ > kMaxWbikLegs || num_joints_ > kMaxWbikJoints) {
    throw std::invalid_argument("WBIK supports at most " + std::to_string(kMaxWbikLegs) +
                                " legs and " + std::to_string(kMaxWbikJoints) + " joints");
  }
  for (const LegInfo& info : robot.legs()) {
    Leg leg;
    leg.chain = std::make_unique<KDL::Chain>(info.chain);
    leg.fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(*leg.chain);
    leg.jac = std::make_unique<KDL::ChainJntToJacSolver>(*leg.chain);
    leg.q = KDL::JntArray(info.chain.getNrOfJoints());
    leg.jacobian = KDL::Jacobian(info.chain.getNrOfJoints());
    leg.joints = info.joints;
    legs_.push_back(std::move(leg));
  }
  q_lo_.resize(num_joints_);
  q_hi_.resize(num_joints_);
  v_max_.resize(num_joints_);
  for (int j = 0; j < num_joints_; ++j) {
    q_lo_[j] = robot.joints()[j].lower;
    q_hi_[j] = robot.joints()[j].upper;
    v_max_[j] = robot.joints()[j].velocity_limit * options.velocity_limit_scale;
  }
  const int rows = 6 + 3 * num_legs_, cols = 6 + num_joints_;
  H_.setZero(rows, cols);
  G_.setZero(cols, cols);
  b_.setZero(rows);
  w_.setZero(rows);
  g_.setZero(cols);
  lo_.setZero(cols);
  hi_.setZero(cols);
  x_.setZero(cols);
  for (int r = 0; r < rows; ++r) {
    w_[r] = r < 3   ? options.weight_base_position
            : r < 6 ? options.weight_base_orientation
                    : options.weight_foot;
  }
}

void Wbik::load_leg(int leg, const Eigen::VectorXd& q) {
  Leg& l = legs_[leg];
  for (size_t k = 0; k < l.joints.size(); ++k) l.q(k) = q[l.joints[k]];
}

void Wbik::add_contact_torques(const Eigen::Matrix3d& base_rot_world, const Eigen::VectorXd& q,
                               const std::array<Eigen::Vector3d, kMaxWbikLegs>& force_world,
                               const std::array<bool, kMaxWbikLegs>& in_contact,
                               Eigen::VectorXd& tau) {
  for (int i = 0; i < num_legs_; ++i) {
    if (!in_contact[i]) continue;
    Leg& l = legs_[i];
    load_leg(i, q);
    l.jac->JntToJac(l.q, l.jacobian);
    const Eigen::Vector3d f_trunk = base_rot_world.transpose() * force_world[i];
    for (size_t k = 0; k < l.joints.size(); ++k) {
      const Eigen::Vector3d col(l.jacobian(0, k), l.jacobian(1, k), l.jacobian(2, k));
      tau[l.joints[k]] -= col.dot(f_trunk);
    }
  }
}

void Wbik::foot_positions_world(const BasePose& base, const Eigen::VectorXd& q,
                                std::array<Eigen::Vector3d, kMaxWbikLegs>& out) {
  for (int i = 0; i < num_legs_; ++i) {
    load_leg(i, q);
    KDL::Frame tip;
    legs_[i].fk->JntToCart(legs_[i].q, tip);
    out[i] = base.pos_world + base.rot_world * Eigen::Vector3d(tip.p.x(), tip.p.y(), tip.p.z());
  }
}

void Wbik::task_jacobian(const BasePose& base, const Eigen::VectorXd& q, QpMatrix& H) {
  H.setZero(6 + 3 * num_legs_, 6 + num_joints_);
  H.block<3, 3>(0, 0).setIdentity();
  H.block<3, 3>(3, 3).setIdentity();
  for (int i = 0; i < num_legs_; ++i) {
    Leg& l = legs_[i];
    load_leg(i, q);
    KDL::Frame tip;
    l.fk->JntToCart(l.q, tip);
    l.jac->JntToJac(l.q, l.jacobian);
    const Eigen::Vector3d r_world =
        base.rot_world * Eigen::Vector3d(tip.p.x(), tip.p.y(), tip.p.z());
    const int row = 6 + 3 * i;
    H.block<3, 3>(row, 0).setIdentity();
    H.block<3, 3>(row, 3) = -skew(r_world);  // omega x r
    for (size_t k = 0; k < l.joints.size(); ++k) {
      const Eigen::Vector3d col(l.jacobian(0, k), l.jacobian(1, k), l.jacobian(2, k));
      H.block<3, 1>(row, 6 + l.joints[k]) = base.rot_world * col;
    }
  }
}

void Wbik::build_qp(const BasePose& base, const Eigen::VectorXd& q) {
  task_jacobian(base, q, H_);
  // G = H' W H + damping, g = -H' W b; the base variables are unbounded.
  G_.noalias() = H_.transpose() * w_.asDiagonal() * H_;
  G_.diagonal().array() += options_.damping;
  g_.noalias() = -(H_.transpose() * w_.asDiagonal() * b_);
  const double inf = std::numeric_limits<double>::infinity();
  lo_.head<6>().setConstant(-inf);
  hi_.head<6>().setConstant(inf);
}

void Wbik::solve_velocity(const BasePose& base, const Eigen::VectorXd& q,
                          const Eigen::Vector3d& base_vel_world,
                          const Eigen::Vector3d& base_angvel_world,
                          const std::array<Eigen::Vector3d, kMaxWbikLegs>& foot_vel_world,
                          Eigen::VectorXd& qd) {
  b_.segment<3>(0) = base_vel_world;
  b_.segment<3>(3) = base_angvel_world;
  for (int i = 0; i < num_legs_; ++i) b_.segment<3>(6 + 3 * i) = foot_vel_world[i];
  build_qp(base, q);
  for (int j = 0; j < num_joints_; ++j) {
    lo_[6 + j] = -v_max_[j];
    hi_[6 + j] = v_max_[j];
  }
  x_.setZero(6 + num_joints_);
  solve_box_qp(G_, g_, lo_, hi_, x_);
  for (int j = 0; j < num_joints_; ++j) qd[j] = std::isfinite(x_[6 + j]) ? x_[6 + j] : 0.0;
}

WbikResult Wbik::solve(const WbikTargets& targets, BasePose& base, Eigen::VectorXd& q) {
  const int cols = 6 + num_joints_;
  WbikResult result;
  // Per-tick velocity budget, measured from where this tick started.
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxWbikJoints, 1> q_start = q.head(num_joints_);
  std::array<Eigen::Vector3d, kMaxWbikLegs> feet;
  const double dt = options_.dt_s;
  for (int it = 0; it <= options_.max_iterations; ++it) {
    // Errors.
    foot_positions_world(base, q, feet);
    b_.segment<3>(0) = targets.base.pos_world - base.pos_world;
    b_.segment<3>(3) = rotation_log(targets.base.rot_world * base.rot_world.transpose());
    double residual = std::max(b_.segment<3>(0).norm(), b_.segment<3>(3).norm());
    for (int i = 0; i < num_legs_; ++i) {
      b_.segment<3>(6 + 3 * i) = targets.foot_pos_world[i] - feet[i];
      residual = std::max(residual, b_.segment<3>(6 + 3 * i).norm());
    }
    result.residual = residual;
    result.iterations = it;
    if (!(residual > options_.tolerance_m)) {
      result.converged = residual <= options_.tolerance_m;  // false for NaN
      return result;
    }
    if (it == options_.max_iterations) break;
    for (int task = 0; task < 2 + num_legs_; ++task) {
      auto e = b_.segment<3>(3 * task);
      const double norm = e.norm();
      if (norm > options_.max_task_step) e *= options_.max_task_step / norm;
    }
    b_ *= options_.gain;
    build_qp(base, q);
    for (int j = 0; j < num_joints_; ++j) {
      lo_[6 + j] = std::max(q_lo_[j] - q[j], q_start[j] - v_max_[j] * dt - q[j]);
      hi_[6 + j] = std::min(q_hi_[j] - q[j], q_start[j] + v_max_[j] * dt - q[j]);
      if (lo_[6 + j] > hi_[6 + j]) lo_[6 + j] = hi_[6 + j] = 0;  // q outside: stay put
    }
    x_.setZero(cols);
    solve_box_qp(G_, g_, lo_, hi_, x_);
    if (!x_.allFinite()) break;  // never write a NaN into the state
    base.pos_world += x_.segment<3>(0);
    base.rot_world = rotation_exp(x_.segment<3>(3)) * base.rot_world;
    for (int j = 0; j < num_joints_; ++j) {
      q[j] = std::clamp(q[j] + x_[6 + j], q_lo_[j], q_hi_[j]);
    }
  }
  return result;
}

}  // namespace evoloco
