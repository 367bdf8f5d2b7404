#include "core/srbd/leg_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/robot/robot_model.h"

namespace evoloco {

void LegGeometry::finish() {
  lateral = hfe.y() + thigh.y() + shank.y();
  thigh2 = thigh.x() * thigh.x() + thigh.z() * thigh.z();
  shank2 = shank.x() * shank.x() + shank.z() * shank.z();
  // t . Ry(q3) s = A cos q3 + B sin q3 = C cos(q3 - psi), in the (x, z) plane.
  knee_a = thigh.x() * shank.x() + thigh.z() * shank.z();
  knee_b = thigh.x() * shank.z() - thigh.z() * shank.x();
  knee_c = std::hypot(knee_a, knee_b);
  for (int k = 0; k < 3; ++k) {
    lower_c[k] = std::cos(q_lower[k]);
    lower_s[k] = std::sin(q_lower[k]);
    upper_c[k] = std::cos(q_upper[k]);
    upper_s[k] = std::sin(q_upper[k]);
    arc_ok[k] = -std::numbers::pi < q_lower[k] && q_lower[k] < q_upper[k] &&
                q_upper[k] < std::numbers::pi && q_upper[k] - q_lower[k] < std::numbers::pi;
  }
}

namespace {

Eigen::Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rot_y(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

}  // namespace

Eigen::Vector3d leg_forward(const LegGeometry& leg, const Eigen::Vector3d& q) {
  return leg.hip + rot_x(q[0]) * (leg.hfe + rot_y(q[1]) * (leg.thigh + rot_y(q[2]) * leg.shank));
}

LegLimits LegLimits::from_robot(const RobotModel& robot, const Eigen::Vector3d& com_body) {
  LegLimits out;
  out.enabled = true;
  out.num_legs = robot.num_legs();
  if (out.num_legs > kMaxFeet) throw std::invalid_argument("leg model: too many legs");
  for (int i = 0; i < out.num_legs; ++i) {
    const LegInfo& info = robot.legs()[i];
    const std::string where = "leg model: leg '" + info.foot_link + "': ";
    if (info.joints.size() != 3) {
      throw std::invalid_argument(where + "has " + std::to_string(info.joints.size()) +
                                  " moving joints; model.legs = urdf needs HAA HFE KFE");
    }
    KDL::Frame T = KDL::Frame::Identity();
    std::array<Eigen::Vector3d, 3> origin, axis;
    int moving = 0;
    for (const KDL::Segment& shared : info.chain.segments) {
      const KDL::Segment seg = shared;
      const KDL::Joint& j = seg.getJoint();
      if (j.getType() != KDL::Joint::None) {
        const KDL::Vector o = T * j.JointOrigin();
        const KDL::Vector a = T.M * j.JointAxis();
        origin[moving] = {o.x(), o.y(), o.z()};
        axis[moving] = {a.x(), a.y(), a.z()};
        ++moving;
      }
      T = T * seg.pose(0.0);
      double x, y, z, w;
      T.M.GetQuaternion(x, y, z, w);
      if (std::abs(x) + std::abs(y) + std::abs(z) > 1e-9) {
        throw std::invalid_argument(where + "segment '" + seg.getName() +
                                    "' is rotated at q = 0; model.legs = urdf needs unrotated "
                                    "joint frames");
      }
    }
    const Eigen::Vector3d expected[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                         Eigen::Vector3d::UnitY()};
    for (int k = 0; k < 3; ++k) {
      if ((axis[k] - expected[k]).norm() > 1e-9) {
        throw std::invalid_argument(where + "joint '" + robot.joints()[info.joints[k]].name +
                                    "' must rotate about +" + (k == 0 ? "x" : "y") +
                                    " for model.legs = urdf");
      }
    }
    LegGeometry& g = out.legs[i];
    g.hip = origin[0] - com_body;
    g.hfe = origin[1] - origin[0];
    g.thigh = origin[2] - origin[1];
    g.shank = Eigen::Vector3d(T.p.x(), T.p.y(), T.p.z()) - origin[2];
    g.foot_radius = info.foot_radius;
    for (int k = 0; k < 3; ++k) {
      const JointInfo& j = robot.joints()[info.joints[k]];
      g.q_lower[k] = j.lower;
      g.q_upper[k] = j.upper;
      g.torque_max[k] = j.effort_limit;
    }
    g.finish();
    // The knee branch of the nominal stance.
    const double q3 = robot.nominal_q()[info.joints[2]];
    const double psi = std::atan2(g.knee_b, g.knee_a);
    g.knee_sign = std::sin(q3 - psi) >= 0 ? 1.0 : -1.0;
    // The model must reproduce KDL's foot at the nominal stance and solve it back.
    Eigen::VectorXd q = robot.nominal_q();
    const Eigen::Vector3d kdl_foot = robot.foot_positions_body(q)[i] - com_body;
    const Eigen::Vector3d q_leg(q[info.joints[0]], q[info.joints[1]], q[info.joints[2]]);
    if ((leg_forward(g, q_leg) - kdl_foot).norm() > 1e-9) {
      throw std::invalid_argument(where + "the HAA-HFE-KFE model disagrees with KDL's kinematics");
    }
    const LegSolution sol = solve_leg(g, kdl_foot);
    if (!sol.reachable || (sol.q - q_leg).norm() > 1e-6) {
      throw std::invalid_argument(where + "the nominal stance does not solve back");
    }
  }
  return out;
}

namespace {

// Joint k at the direction (c, s) (any length) is within its limits: by solve_leg's atan2 and
// comparison, or (kAngles false) first by the cross products of (c, s) with the limits'
// directions. Both positive means the angle is inside the range (an arc under pi wide, not
// wrapping past +-pi); more than 1e-9 of the length inside, it is inside by more than 1e-9
// rad, which atan2's error (an ulp) and the directions' rounding cannot undo.
template <bool kAngles>
bool joint_within(const LegGeometry& g, int k, double c, double s, double& q) {
  if constexpr (!kAngles) {
    if (g.arc_ok[k]) {
      constexpr double kMargin = 1e-9;  // rad
      const double above_lower = g.lower_c[k] * s - g.lower_s[k] * c;
      const double below_upper = g.upper_s[k] * c - g.upper_c[k] * s;
      const double margin2 = kMargin * kMargin * (c * c + s * s);
      if (above_lower > 0 && below_upper > 0 && above_lower * above_lower > margin2 &&
          below_upper * below_upper > margin2) {
        return true;
      }
    }
  }
  q = std::atan2(s, c);
  return q >= g.q_lower[k] && q <= g.q_upper[k];
}

template <bool kAngles>
LegSolution solve(const LegGeometry& g, const Eigen::Vector3d& foot) {
  LegSolution s;
  const Eigen::Vector3d d = foot - g.hip;
  const double rho2 = d.y() * d.y() + d.z() * d.z();
  const double L = g.lateral;
  if (!(rho2 > L * L)) return s;
  const double rho = std::sqrt(rho2);
  const double cb = L / rho, sb = std::sqrt(std::max(0.0, 1.0 - cb * cb));
  const double cp = d.y() / rho, sp = d.z() / rho;
  const double c1 = cp * cb - sp * sb, s1 = sp * cb + cp * sb;  // q1 = phi + acos(L / rho)
  s.cos_haa = c1;
  s.sin_haa = s1;
  double q[3] = {0, 0, 0};
  const bool haa_ok = joint_within<kAngles>(g, 0, c1, s1, q[0]);
  // Foot in the HAA frame, then relative to HFE in the leg plane (x, z).
  const double zh = -s1 * d.y() + c1 * d.z();
  const double hx = d.x() - g.hfe.x(), hz = zh - g.hfe.z();
  const double h2 = hx * hx + hz * hz;
  const double kappa = (h2 - g.thigh2 - g.shank2) / (2.0 * g.knee_c);
  if (!(std::abs(kappa) <= 1.0)) {
    if constexpr (kAngles) s.q[0] = q[0];
    return s;
  }
  const double sd = g.knee_sign * std::sqrt(std::max(0.0, 1.0 - kappa * kappa));
  const double cpsi = g.knee_a / g.knee_c, spsi = g.knee_b / g.knee_c;
  const double c3 = cpsi * kappa - spsi * sd, s3 = spsi * kappa + cpsi * sd;  // q3 = psi + delta
  const bool kfe_ok = joint_within<kAngles>(g, 2, c3, s3, q[2]);
  // v = t + Ry(q3) s; Ry(a) (x, z) = (c x + s z, -s x + c z); q2 rotates v onto h.
  const double vx = g.thigh.x() + c3 * g.shank.x() + s3 * g.shank.z();
  const double vz = g.thigh.z() - s3 * g.shank.x() + c3 * g.shank.z();
  const double c2n = vx * hx + vz * hz, s2n = vz * hx - vx * hz;
  const bool hfe_ok = joint_within<kAngles>(g, 1, c2n, s2n, q[1]);
  const double c2 = c2n / h2, s2 = s2n / h2;
  s.knee_xz = {g.hfe.x() + c2 * g.thigh.x() + s2 * g.thigh.z(),
               g.hfe.z() - s2 * g.thigh.x() + c2 * g.thigh.z()};
  if constexpr (kAngles) s.q = {q[0], q[1], q[2]};
  s.reachable = haa_ok && hfe_ok && kfe_ok;
  return s;
}

}  // namespace

LegSolution solve_leg(const LegGeometry& g, const Eigen::Vector3d& foot) {
  return solve<true>(g, foot);
}

LegSolution solve_leg_reach(const LegGeometry& g, const Eigen::Vector3d& foot) {
  return solve<false>(g, foot);
}

Eigen::Vector3d leg_torques(const LegGeometry& g, const LegSolution& sol,
                            const Eigen::Vector3d& contact, const Eigen::Vector3d& f) {
  const Eigen::Vector3d c = contact - g.hip;
  const double c1 = sol.cos_haa, s1 = sol.sin_haa;
  // Into the HAA frame: Rx(-q1).
  const double cy = c1 * c.y() + s1 * c.z(), cz = -s1 * c.y() + c1 * c.z();
  const double fy = c1 * f.y() + s1 * f.z(), fz = -s1 * f.y() + c1 * f.z();
  const double cx = c.x(), fx = f.x();
  // tau_j = axis_j . ((c - origin_j) x f): HAA about x through 0, HFE and KFE about y.
  const double t1 = cy * fz - cz * fy;
  const double t2 = (cz - g.hfe.z()) * fx - (cx - g.hfe.x()) * fz;
  const double t3 = (cz - sol.knee_xz.y()) * fx - (cx - sol.knee_xz.x()) * fz;
  return {t1, t2, t3};
}

double torque_scale(const LegGeometry& g, const Eigen::Vector3d& tau) {
  double s = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double a = std::abs(tau[k]);
    if (a > g.torque_max[k]) s = std::min(s, g.torque_max[k] / a);
  }
  return s;
}

}  // namespace evoloco
