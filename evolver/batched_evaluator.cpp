#include "evolver/batched_evaluator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "core/srbd/policy_io.h"
#include "evolver/simd_lanes.h"

namespace evoloco {

using simd::kLanes;
using simd::select;
using simd::splat;
using simd::splat_i;
using simd::VF;
using simd::VI;
using simd::vmax;
using simd::vmin;

namespace {

// The lanes of one register group: state, quantities derived from it (shared by the policy
// input of the next step, the model's box test and the episode accounting) and the sums.
// Feet are on flat ground: their z is always 0 (initial_state and foothold set it), so only
// x, y are kept.
struct alignas(64) Lanes {
  VF px, py, pz, vx, vy, vz;              // m, m/s, world
  VF R[9];                                // R_world_body, row-major
  VF wx, wy, wz;                          // rad/s, body
  VF foot_x[kMaxFeet], foot_y[kMaxFeet];  // m, stance point (swing: lift-off point)
  VF next_x[kMaxFeet], next_y[kMaxFeet];  // m, planned foothold
  VI phase[kMaxFeet];                     // phase mod T
  VI stance[kMaxFeet];                    // -1 stance, 0 swing
  // Derived from the state (derive()).
  VF off_x[kMaxFeet], off_y[kMaxFeet], off_z[kMaxFeet];  // m, foot offset from nominal, body
  VI outside[kMaxFeet];                                  // offset beyond the box
  VF ea, eb, ec;                                         // rad, Euler XYZ
  VF cos_yaw, sin_yaw;                                   // of the heading yaw
  // EpisodeSums of run_episode.
  VF s_xx, s_yy, s_xy, s_cos, s_sin, s_tilt2, s_height2, s_box;
  VI s_fallen, steps;
};
static_assert(sizeof(Lanes) % sizeof(VF) == 0);

// Per lane, what a perturbed episode of an ensemble ([robust], K > 1) changes: the model error,
// the push, the input noise and delay (core/srbd/perturbation.h).
constexpr int kMaxMeasured =
    policy_num_measured_inputs(kMaxFeet);  // network inputs measured from the state
struct alignas(64) RobustLanes {
  VF inv_mass, weight;      // 1/m', m' g
  VF i_scale, inv_i_scale;  // of the inertia
  VF mu;
  VF half[3];                          // m, foot box
  VF com_x, com_y;                     // m, COM offset, body axes
  VF push_x, push_y;                   // N, world
  VI push_begin, push_end;             // steps
  VF sd_pos, sd_vel, sd_ang, sd_rate;  // input noise standard deviations
  VI noise_key, delay;
  VF hist[RobustOptions::kMaxDelay + 1][kMaxMeasured];  // measured inputs, newest first
};
static_assert(sizeof(RobustLanes) % sizeof(VF) == 0);

struct alignas(64) Slot {
  VF v;
};

}  // namespace

struct BatchedKernel {
  // Model.
  int n = 0;  // feet
  float dt, mass, inv_mass, gravity, mu, fn_min, fn_max, k_foot;
  float half[3];
  bool unload;
  float nom[kMaxFeet][3];
  float I[9], I_inv[9];
  float z_start;  // m, start_height (policy input and height terms)
  float x0, y0;   // m, start of the COM
  int T, swing;
  // Policy and mapping.
  PolicyShape shape;
  int P = 0;
  float f0, residual, ft_scale, att_kp, att_kd, yaw_kd, h_kp, h_kd;
  bool attitude, vertical, yaw_damper;
  // Legs (model.legs = urdf): per leg, LegGeometry in float.
  bool legs = false;
  struct Leg {
    float hip[3], hfe_x, hfe_z, thigh_x, thigh_z, shank_x, shank_z, lateral, radius;
    float len2, inv_2c, cpsi, spsi, knee_sign, tau_max[3];
    float mid_c[3], mid_s[3], half_c[3];  // cos, sin of the limits' middle, cos of half range
  } leg[kMaxFeet];
  // The leg of stance foot i at s_t (solve_leg in float): contact point rel. HAA (body axes),
  // the HAA rotation and the knee. Returns the lanes whose leg reaches the foot within limits.
  struct LegState {
    VF c1, s1, cx, cy, cz, knee_x, knee_z;
  };
  VI leg_solve(const Lanes& s, int i, LegState& ls) const {
    const Leg& g = leg[i];
    const VF* R = s.R;
    const VF dx = s.foot_x[i] - s.px, dy = s.foot_y[i] - s.py, dz = -s.pz;
    // contact rel. the COM, body axes, then rel. HAA; the centre is `radius` up along world z.
    ls.cx = R[0] * dx + R[3] * dy + R[6] * dz - g.hip[0];
    ls.cy = R[1] * dx + R[4] * dy + R[7] * dz - g.hip[1];
    ls.cz = R[2] * dx + R[5] * dy + R[8] * dz - g.hip[2];
    const VF ex = ls.cx + g.radius * R[6], ey = ls.cy + g.radius * R[7],
             ez = ls.cz + g.radius * R[8];
    const VF rho2 = ey * ey + ez * ez;
    const VI ok_rho = rho2 > g.lateral * g.lateral;
    const VF inv_rho = 1.0f / simd::vsqrt(select(ok_rho, rho2, splat(1.0f)));
    const VF cb = g.lateral * inv_rho, sb = simd::vsqrt(vmax(1.0f - cb * cb, VF{}));
    const VF cp = ey * inv_rho, sp = ez * inv_rho;
    ls.c1 = cp * cb - sp * sb;
    ls.s1 = sp * cb + cp * sb;
    const VF zh = -ls.s1 * ey + ls.c1 * ez;
    const VF hx = ex - g.hfe_x, hz = zh - g.hfe_z;
    const VF h2 = hx * hx + hz * hz;
    const VF kappa = (h2 - g.len2) * g.inv_2c;
    const VI ok_knee = simd::vabs(kappa) <= 1.0f;
    const VF sd = g.knee_sign * simd::vsqrt(vmax(1.0f - kappa * kappa, VF{}));
    const VF c3 = g.cpsi * kappa - g.spsi * sd, s3 = g.spsi * kappa + g.cpsi * sd;
    const VF vx = g.thigh_x + c3 * g.shank_x + s3 * g.shank_z;
    const VF vz = g.thigh_z - s3 * g.shank_x + c3 * g.shank_z;
    const VF c2n = vx * hx + vz * hz, s2n = vz * hx - vx * hz;
    const VF inv_h2 = 1.0f / vmax(h2, splat(1e-12f));
    const VF c2 = c2n * inv_h2, s2 = s2n * inv_h2;
    ls.knee_x = g.hfe_x + c2 * g.thigh_x + s2 * g.thigh_z;
    ls.knee_z = g.hfe_z - s2 * g.thigh_x + c2 * g.thigh_z;
    // q in [lo, hi] <=> cos(q - mid) >= cos(half): one dot product per joint, no atan2.
    const VI in1 = ls.c1 * g.mid_c[0] + ls.s1 * g.mid_s[0] >= g.half_c[0];
    const VI in2 = c2 * g.mid_c[1] + s2 * g.mid_s[1] >= g.half_c[1];
    const VI in3 = c3 * g.mid_c[2] + s3 * g.mid_s[2] >= g.half_c[2];
    return ok_rho & ok_knee & in1 & in2 & in3;
  }
  // The factor that brings the joint torques J^T f of force f (world) within the limits.
  VF leg_torque_scale(const Lanes& s, int i, const LegState& ls, VF fx, VF fy, VF fz) const {
    const Leg& g = leg[i];
    const VF* R = s.R;
    const VF bx = R[0] * fx + R[3] * fy + R[6] * fz;  // body axes
    const VF by = R[1] * fx + R[4] * fy + R[7] * fz;
    const VF bz = R[2] * fx + R[5] * fy + R[8] * fz;
    const VF cy = ls.c1 * ls.cy + ls.s1 * ls.cz, cz = -ls.s1 * ls.cy + ls.c1 * ls.cz;  // HAA frame
    const VF fy_h = ls.c1 * by + ls.s1 * bz, fz_h = -ls.s1 * by + ls.c1 * bz;
    const VF t1 = cy * fz_h - cz * fy_h;
    const VF t2 = (cz - g.hfe_z) * bx - (ls.cx - g.hfe_x) * fz_h;
    const VF t3 = (cz - ls.knee_z) * bx - (ls.cx - ls.knee_x) * fz_h;
    VF k = splat(1.0f);
    const VF t[3] = {simd::vabs(t1), simd::vabs(t2), simd::vabs(t3)};
    for (int j = 0; j < 3; ++j) {
      const VI over = t[j] > g.tau_max[j];
      k = select(over, vmin(k, g.tau_max[j] / select(over, t[j], splat(1.0f))), k);
    }
    return k;
  }
  // Episode.
  EpisodeRules rules;
  FitnessWeights weights;
  int num_cells = 0;
  Lanes init;  // every lane at model.initial_state(), derived, zero sums
  // Ensemble ([robust]).
  RobustOptions robust;
  int max_delay = 0;  // robust.delay.hi
  bool noise = false;

  // kFeet, kHidden: the shape as compile-time constants (0: read n and shape at run time).
  // kRobust: lanes run perturbed episodes with the per-lane values of `rl`.
  template <int kFeet = 0, bool kRobust = false>
  void derive(Lanes& s, const RobustLanes* rl) const;
  // One policy step of every lane, then the accounting; returns the lanes whose episode ended
  // (bits) and sets their `invalid` / `terminated` masks.
  template <int kFeet = 0, int kHidden = 0, bool kRobust = false>
  uint32_t step(Lanes& s, RobustLanes* rl, const Slot* w, VI& invalid, VI& terminated) const;
};

namespace {

float f(double x) {
  return static_cast<float>(x);
}

void set_lane(VF& v, int l, float x) {
  v[l] = x;
}

}  // namespace

template <int kFeet, bool kRobust>
void BatchedKernel::derive(Lanes& s, const RobustLanes* rl) const {
  const int n = kFeet ? kFeet : this->n;
  VF hx = splat(half[0]), hy = splat(half[1]), hz = splat(half[2]);
  if constexpr (kRobust) hx = rl->half[0], hy = rl->half[1], hz = rl->half[2];
  const VF* R = s.R;
  s.ea = simd::vatan2(-R[5], R[8]);
  s.eb = simd::vasin(vmax(vmin(R[2], splat(1.0f)), splat(-1.0f)));
  s.ec = simd::vatan2(-R[1], R[0]);
  const VF h2 = R[0] * R[0] + R[3] * R[3];
  const VI ok = h2 > 0.0f;
  const VF inv = 1.0f / simd::vsqrt(select(ok, h2, splat(1.0f)));
  s.cos_yaw = select(ok, R[0] * inv, splat(1.0f));  // atan2(0, 0) = 0
  s.sin_yaw = select(ok, R[3] * inv, VF{});
  for (int i = 0; i < n; ++i) {
    const VF dx = s.foot_x[i] - s.px, dy = s.foot_y[i] - s.py, dz = -s.pz;
    s.off_x[i] = R[0] * dx + R[3] * dy + R[6] * dz - nom[i][0];
    s.off_y[i] = R[1] * dx + R[4] * dy + R[7] * dz - nom[i][1];
    s.off_z[i] = R[2] * dx + R[5] * dy + R[8] * dz - nom[i][2];
    s.outside[i] = (simd::vabs(s.off_x[i]) > hx) | (simd::vabs(s.off_y[i]) > hy) |
                   (simd::vabs(s.off_z[i]) > hz);
  }
}

template <int kFeet, int kHidden, bool kRobust>
uint32_t BatchedKernel::step(Lanes& s, RobustLanes* rl, const Slot* w, VI& invalid,
                             VI& terminated) const {
  const int n = kFeet ? kFeet : this->n;
  // --- 1. network input from s_t (PolicyRunner::inputs) and the network (policy_forward).
  const int NI = kFeet ? policy_num_inputs(kFeet) : shape.num_inputs;
  const int NH = kHidden ? kHidden : shape.num_hidden;
  const int NO = kFeet ? policy_num_outputs(kFeet) : shape.num_outputs;
  VF in[kMaxPolicyInputs + 1];
  in[kPolicyInputHeight] = s.pz - z_start;
  in[kPolicyInputVelocity] = s.vx, in[kPolicyInputVelocity + 1] = s.vy;
  in[kPolicyInputVelocity + 2] = s.vz;
  in[kPolicyInputEuler] = s.ea, in[kPolicyInputEuler + 1] = s.eb, in[kPolicyInputEuler + 2] = s.ec;
  in[kPolicyInputOmega] = s.wx, in[kPolicyInputOmega + 1] = s.wy, in[kPolicyInputOmega + 2] = s.wz;
  const float inv_T = 1.0f / static_cast<float>(T);
  for (int i = 0; i < n; ++i) {
    in[policy_input_foot_offset(i)] = s.off_x[i];
    in[policy_input_foot_offset(i) + 1] = s.off_y[i];
    in[policy_input_foot_offset(i) + 2] = s.off_z[i];
    in[policy_input_phase(n, i)] = simd::to_float(s.phase[i]) * inv_T;
  }
  if constexpr (kRobust) {
    const int M =
        policy_num_measured_inputs(n);  // measured inputs (the phases are the controller's clock)
    if (noise) {
      const simd::VU key = reinterpret_cast<simd::VU>(rl->noise_key);
      const simd::VU stepu = reinterpret_cast<simd::VU>(s.steps) * 0x9E3779B1u;
      for (int j = 0; j < M; ++j) {
        const VF sd = j == 0   ? rl->sd_pos
                      : j < 4  ? rl->sd_vel
                      : j < 7  ? rl->sd_ang
                      : j < 10 ? rl->sd_rate
                               : rl->sd_pos;
        in[j] += sd * simd::noise_unit(
                          simd::noise_hash(key ^ stepu ^ (static_cast<uint32_t>(j) * 0x85EBCA77u)));
      }
    }
    if (max_delay > 0) {
      const VI fresh = s.steps == 0;  // the first step fills the history
      for (int j = 0; j < M; ++j) {
        for (int k = max_delay; k > 0; --k) {
          rl->hist[k][j] = select(fresh, in[j], rl->hist[k - 1][j]);
        }
        rl->hist[0][j] = in[j];
        VF v = in[j];
        for (int k = 1; k <= max_delay; ++k) v = select(rl->delay == k, rl->hist[k][j], v);
        in[j] = v;
      }
    }
  }
  in[NI] = VF{};  // padding for the pairwise loop
  const Slot* w1 = w;
  const Slot* b1 = w1 + NH * NI;
  const Slot* w2 = b1 + NH;
  const Slot* b2 = w2 + NO * NH;
  VF hidden[kMaxPolicyHidden];
  for (int h = 0; h < NH; ++h) {
    const Slot* row = w1 + h * NI;
    VF a0 = b1[h].v, a1 = VF{};  // two chains for instruction-level parallelism
    int i = 0;
    for (; i + 1 < NI; i += 2) {
      a0 += row[i].v * in[i];
      a1 += row[i + 1].v * in[i + 1];
    }
    if (i < NI) a0 += row[i].v * in[i];
    hidden[h] = simd::vtanh(a0 + a1);
  }
  VF out[kMaxPolicyOutputs];
  for (int o = 0; o < NO; ++o) {
    const Slot* row = w2 + o * NH;
    VF a = b2[o].v;
    for (int h = 0; h < NH; ++h) a += row[h].v * hidden[h];
    out[o] = simd::vtanh(a);
  }

  // --- 2. outputs -> wanted forces (PolicyRunner::forces_from_outputs), at s_t.
  const VF* R = s.R;
  VF rx[kMaxFeet], ry[kMaxFeet], st[kMaxFeet];  // r = foot - COM (world), stance 1/0
  VF n_stance = VF{};
  for (int i = 0; i < n; ++i) {
    rx[i] = s.foot_x[i] - s.px;
    ry[i] = s.foot_y[i] - s.py;
    st[i] = select(s.stance[i], splat(1.0f), VF{});
    n_stance += st[i];
  }
  VF tau_x = VF{}, tau_y = VF{};
  if (attitude) {
    // tilt = e_z x z_body = (-R12, R02, 0); omega_world = R omega_body.
    const VF owx = R[0] * s.wx + R[1] * s.wy + R[2] * s.wz;
    const VF owy = R[3] * s.wx + R[4] * s.wy + R[5] * s.wz;
    tau_x = att_kp * R[5] - att_kd * owx;
    tau_y = -att_kp * R[2] - att_kd * owy;
  }
  VF dfz_att[kMaxFeet];
  for (int i = 0; i < n; ++i) dfz_att[i] = VF{};
  if (vertical) {
    // df = A^T (A A^T + 0.01 I)^-1 (tau_x, tau_y, 0), columns (r_y, -r_x, 1) of stance feet.
    constexpr float reg = static_cast<float>(kAttitudeVerticalRegularisation);
    VF m00 = splat(reg), m01 = VF{}, m02 = VF{}, m11 = splat(reg), m12 = VF{};
    const VF m22 = n_stance + reg;
    for (int i = 0; i < n; ++i) {
      const VF ay = st[i] * ry[i], ax = st[i] * rx[i];
      m00 += ay * ry[i];
      m01 -= ay * rx[i];
      m02 += ay;
      m11 += ax * rx[i];
      m12 -= ax;
    }
    const VF c00 = m11 * m22 - m12 * m12, c01 = m02 * m12 - m01 * m22, c02 = m01 * m12 - m02 * m11,
             c11 = m00 * m22 - m02 * m02, c12 = m01 * m02 - m00 * m12;
    const VF inv_det = 1.0f / (m00 * c00 + m01 * c01 + m02 * c02);
    const VF x0v = (c00 * tau_x + c01 * tau_y) * inv_det;
    const VF x1v = (c01 * tau_x + c11 * tau_y) * inv_det;
    const VF x2v = (c02 * tau_x + c12 * tau_y) * inv_det;
    VF gx = VF{}, gy = VF{};
    for (int i = 0; i < n; ++i) {
      dfz_att[i] = st[i] * (ry[i] * x0v - rx[i] * x1v + x2v);
      gx += dfz_att[i] * ry[i];
      gy -= dfz_att[i] * rx[i];
    }
    tau_x -= gx;
    tau_y -= gy;
  }
  VF tau_z = VF{}, inv_r2 = VF{};
  if (yaw_damper) {
    tau_z = -yaw_kd * (R[6] * s.wx + R[7] * s.wy + R[8] * s.wz);
    VF r2 = VF{};
    for (int i = 0; i < n; ++i) r2 += st[i] * (rx[i] * rx[i] + ry[i] * ry[i]);
    const VI use = r2 > static_cast<float>(kYawDamperMinLever2_m2);
    inv_r2 = select(use, 1.0f / select(use, r2, splat(1.0f)), VF{});
  }
  const VI any_stance = n_stance > 0.0f;
  const VF inv_ns = select(any_stance, 1.0f / select(any_stance, n_stance, splat(1.0f)), VF{});
  const VF dfz = (mass * (-h_kp * (s.pz - z_start) - h_kd * s.vz)) * inv_ns;
  const VF inv_nsh =
      inv_ns /
      vmax(s.pz, splat(static_cast<float>(kAttitudeMinLever_m)));  // foot z = 0: h = max(0.1, z)
  const VF tx_share = -tau_y * inv_nsh, ty_share = tau_x * inv_nsh;
  const VF yaw_x = -tau_z * inv_r2, yaw_y = tau_z * inv_r2;

  // --- 3. the model step (SrbdModel::step): forces, wrench, Newton-Euler, integration.
  VF F_x = VF{}, F_y = VF{}, F_z = splat(-mass * gravity);
  VF T_x = VF{}, T_y = VF{}, T_z = VF{};
  VF lever_x = VF{}, lever_y = VF{}, lever_z = VF{};  // R c: the COM offset in the world
  VF mu_l = splat(mu);
  if constexpr (kRobust) {
    F_z = -rl->weight;
    const VI pushed = (s.steps >= rl->push_begin) & (s.steps < rl->push_end);
    F_x = select(pushed, rl->push_x, VF{});
    F_y = select(pushed, rl->push_y, VF{});
    lever_x = R[0] * rl->com_x + R[1] * rl->com_y;
    lever_y = R[3] * rl->com_x + R[4] * rl->com_y;
    lever_z = R[6] * rl->com_x + R[7] * rl->com_y;
    mu_l = rl->mu;
  }
  for (int i = 0; i < n; ++i) {
    const VF fz_net = f0 * (1.0f + residual * out[policy_output(i, 2)]);
    const VF fxh = ft_scale * fz_net * out[policy_output(i, 0)];
    const VF fyh = ft_scale * fz_net * out[policy_output(i, 1)];
    VF wx = s.cos_yaw * fxh - s.sin_yaw * fyh;
    VF wy = s.sin_yaw * fxh + s.cos_yaw * fyh;
    VF wz = fz_net;
    const VI sm = s.stance[i];
    wx = select(sm, wx + tx_share + yaw_x * ry[i], wx);
    wy = select(sm, wy + ty_share + yaw_y * rx[i], wy);
    wz = select(sm, wz + dfz + dfz_att[i], wz);
    // project_force, only for stance feet inside their box (and their leg's reach).
    VI active = unload ? (sm & ~s.outside[i]) : sm;
    LegState ls;
    if (legs) active &= leg_solve(s, i, ls);
    VF fz = select(active, vmax(vmin(wz, splat(fn_max)), splat(fn_min)), VF{});
    VF ft;
    if constexpr (kRobust) {
      ft = mu_l * fz;
    } else {
      ft = mu * fz;
    }
    VF fx = vmax(vmin(wx, ft), -ft);  // 0 where inactive (ft = 0)
    VF fy = vmax(vmin(wy, ft), -ft);
    if (legs) {
      const VF k = leg_torque_scale(s, i, ls, fx, fy, fz);
      fx *= k, fy *= k, fz *= k;
    }
    F_x += fx;
    F_y += fy;
    F_z += fz;
    if constexpr (kRobust) {  // r x f with r = (rx, ry, -z) - R c
      const VF ax = rx[i] - lever_x, ay = ry[i] - lever_y, az = -s.pz - lever_z;
      T_x += ay * fz - az * fy;
      T_y += az * fx - ax * fz;
      T_z += ax * fy - ay * fx;
    } else {
      // r x f with r = (rx, ry, -z)
      T_x += ry[i] * fz + s.pz * fy;
      T_y += -s.pz * fx - rx[i] * fz;
      T_z += rx[i] * fy - ry[i] * fx;
    }
  }
  // omega_dot = I^-1 (R^T tau - w x I w)
  const VF tb_x = R[0] * T_x + R[3] * T_y + R[6] * T_z;
  const VF tb_y = R[1] * T_x + R[4] * T_y + R[7] * T_z;
  const VF tb_z = R[2] * T_x + R[5] * T_y + R[8] * T_z;
  VF Iw_x = I[0] * s.wx + I[1] * s.wy + I[2] * s.wz;
  VF Iw_y = I[3] * s.wx + I[4] * s.wy + I[5] * s.wz;
  VF Iw_z = I[6] * s.wx + I[7] * s.wy + I[8] * s.wz;
  if constexpr (kRobust) Iw_x *= rl->i_scale, Iw_y *= rl->i_scale, Iw_z *= rl->i_scale;
  const VF e_x = tb_x - (s.wy * Iw_z - s.wz * Iw_y);
  const VF e_y = tb_y - (s.wz * Iw_x - s.wx * Iw_z);
  const VF e_z = tb_z - (s.wx * Iw_y - s.wy * Iw_x);
  if constexpr (kRobust) {
    s.vx += (F_x * rl->inv_mass) * dt;
    s.vy += (F_y * rl->inv_mass) * dt;
    s.vz += (F_z * rl->inv_mass) * dt;
  } else {
    s.vx += (F_x * inv_mass) * dt;
    s.vy += (F_y * inv_mass) * dt;
    s.vz += (F_z * inv_mass) * dt;
  }
  s.px += s.vx * dt;
  s.py += s.vy * dt;
  s.pz += s.vz * dt;
  if constexpr (kRobust) {
    s.wx += ((I_inv[0] * e_x + I_inv[1] * e_y + I_inv[2] * e_z) * rl->inv_i_scale) * dt;
    s.wy += ((I_inv[3] * e_x + I_inv[4] * e_y + I_inv[5] * e_z) * rl->inv_i_scale) * dt;
    s.wz += ((I_inv[6] * e_x + I_inv[7] * e_y + I_inv[8] * e_z) * rl->inv_i_scale) * dt;
  } else {
    s.wx += (I_inv[0] * e_x + I_inv[1] * e_y + I_inv[2] * e_z) * dt;
    s.wy += (I_inv[3] * e_x + I_inv[4] * e_y + I_inv[5] * e_z) * dt;
    s.wz += (I_inv[6] * e_x + I_inv[7] * e_y + I_inv[8] * e_z) * dt;
  }
  {
    // R <- R exp([theta]x), theta = omega dt: exp = I + a K + b K^2, K^2 = theta theta^T - t2 I,
    // a = sin(t)/t, b = (1 - cos t)/t^2 by their Taylor series to t^8 (truncation below 3e-11
    // for t <= 0.5 rad); lanes beyond that take the exact formula.
    const VF tx = s.wx * dt, ty = s.wy * dt, tz = s.wz * dt;
    const VF t2 = tx * tx + ty * ty + tz * tz;
    VF a = 1.0f + t2 * (-1.0f / 6 + t2 * (1.0f / 120 + t2 * (-1.0f / 5040 + t2 * (1.0f / 362880))));
    VF b =
        0.5f + t2 * (-1.0f / 24 + t2 * (1.0f / 720 + t2 * (-1.0f / 40320 + t2 * (1.0f / 3628800))));
    if (const uint32_t large = simd::lane_bits(~(t2 <= 0.25f))) {  // also NaN
      for (int l = 0; l < kLanes; ++l) {
        if (!(large >> l & 1u)) continue;
        const double q2 = t2[l], q = std::sqrt(q2);
        a[l] = f(std::sin(q) / q);
        b[l] = f((1.0 - std::cos(q)) / q2);
      }
    }
    const VF bxy = b * tx * ty, bxz = b * tx * tz, byz = b * ty * tz;
    const VF E00 = 1.0f + b * (tx * tx - t2), E11 = 1.0f + b * (ty * ty - t2),
             E22 = 1.0f + b * (tz * tz - t2);
    const VF E01 = bxy - a * tz, E10 = bxy + a * tz;
    const VF E02 = bxz + a * ty, E20 = bxz - a * ty;
    const VF E12 = byz - a * tx, E21 = byz + a * tx;
    for (int r = 0; r < 3; ++r) {
      const VF r0 = R[3 * r], r1 = R[3 * r + 1], r2 = R[3 * r + 2];
      s.R[3 * r + 0] = r0 * E00 + r1 * E10 + r2 * E20;
      s.R[3 * r + 1] = r0 * E01 + r1 * E11 + r2 * E21;
      s.R[3 * r + 2] = r0 * E02 + r1 * E12 + r2 * E22;
    }
  }
  s.steps += 1;
  // Phases: lift-off plans the foothold from s_{t+1}, touch-down places the foot.
  {
    const VF bv_x = R[0] * s.vx + R[3] * s.vy + R[6] * s.vz;  // R^T v
    const VF bv_y = R[1] * s.vx + R[4] * s.vy + R[7] * s.vz;
    const VF bv_z = R[2] * s.vx + R[5] * s.vy + R[8] * s.vz;
    for (int i = 0; i < n; ++i) {
      VI k = s.phase[i] + 1;
      k = select(k == T, VI{}, k);
      s.phase[i] = k;
      const VI lift = swing > 0 ? (k == 0) : VI{};
      const VI down = ~lift & (k == swing);
      if (simd::lane_bits(lift)) {
        const VF qx = nom[i][0] + k_foot * bv_x, qy = nom[i][1] + k_foot * bv_y,
                 qz = nom[i][2] + k_foot * bv_z;
        s.next_x[i] = select(lift, s.px + (R[0] * qx + R[1] * qy + R[2] * qz), s.next_x[i]);
        s.next_y[i] = select(lift, s.py + (R[3] * qx + R[4] * qy + R[5] * qz), s.next_y[i]);
      }
      s.foot_x[i] = select(down, s.next_x[i], s.foot_x[i]);
      s.foot_y[i] = select(down, s.next_y[i], s.foot_y[i]);
      s.stance[i] = (s.stance[i] & ~lift) | down;
    }
  }

  // --- 4. episode rules and sums on s_{t+1} (run_episode).
  derive<kFeet, kRobust>(s, rl);
  {
    VF z = VF{};  // 0 where finite, NaN otherwise
    const VF* fields[] = {&s.px, &s.py, &s.pz, &s.vx, &s.vy, &s.vz, &s.wx, &s.wy, &s.wz};
    for (const VF* v : fields) z += *v * 0.0f;
    for (int k = 0; k < 9; ++k) z += s.R[k] * 0.0f;
    invalid = ~(z == 0.0f);
  }
  const VF x = s.px - x0, y = s.py - y0, dz = s.pz - z_start;
  VF box = VF{};
  VI any_out = VI{};
  for (int i = 0; i < n; ++i) any_out |= s.outside[i] & s.stance[i];
  if (simd::lane_bits(any_out)) {
    for (int i = 0; i < n; ++i) {
      VF hx = splat(half[0]), hy = splat(half[1]), hz = splat(half[2]);
      if constexpr (kRobust) hx = rl->half[0], hy = rl->half[1], hz = rl->half[2];
      const VF ex = vmax(simd::vabs(s.off_x[i]) - hx, VF{});
      const VF ey = vmax(simd::vabs(s.off_y[i]) - hy, VF{});
      const VF ez = vmax(simd::vabs(s.off_z[i]) - hz, VF{});
      box += select(s.stance[i], simd::vsqrt(ex * ex + ey * ey + ez * ez), VF{});
    }
  }
  const VI fallen = (s.pz < f(rules.min_height_m)) | (simd::vabs(s.ea) > f(rules.max_tilt_rad)) |
                    (simd::vabs(s.eb) > f(rules.max_tilt_rad));
  s.s_xx += x * x;
  s.s_yy += y * y;
  s.s_xy += x * y;
  s.s_cos += s.cos_yaw;
  s.s_sin += s.sin_yaw;
  s.s_tilt2 += s.ea * s.ea + s.eb * s.eb;
  s.s_height2 += dz * dz;
  s.s_box += box;
  s.s_fallen -= fallen;  // masks are -1
  terminated = VI{};
  if (rules.on_fall == ViolationRule::terminate) terminated |= fallen;
  if (rules.on_box == ViolationRule::terminate) terminated |= box > 0.0f;
  return simd::lane_bits(invalid | terminated | (s.steps == rules.steps));
}

namespace {

// Writes lane l of every field of `from` into `to`.
void copy_lane(Lanes& to, const Lanes& from, int l) {
  auto* t = reinterpret_cast<unsigned char*>(&to);
  const auto* s = reinterpret_cast<const unsigned char*>(&from);
  for (size_t off = 0; off < sizeof(Lanes); off += sizeof(VF)) {
    std::memcpy(t + off + 4 * l, s + off + 4 * l, 4);
  }
}

float lane(const VF& v, int l) {
  return v[l];
}
int lane(const VI& v, int l) {
  return v[l];
}

// Flush denormals to zero for the lifetime of the guard (decaying float quantities would
// otherwise hit the slow denormal path; values below 1e-38 do not matter here).
class FlushDenormals {
 public:
  FlushDenormals() {
#if defined(__SSE__)
    saved_ = _mm_getcsr();
    _mm_setcsr(saved_ | 0x8040);  // FTZ | DAZ
#endif
  }
  ~FlushDenormals() {
#if defined(__SSE__)
    _mm_setcsr(saved_);
#endif
  }
  FlushDenormals(const FlushDenormals&) = delete;
  FlushDenormals& operator=(const FlushDenormals&) = delete;

 private:
  unsigned saved_ = 0;
};

}  // namespace

// The stream's shared state: the queued batches and the worker threads (docs/evolver.md,
// "Pipeline"). Lanes take tasks from the oldest batch with tasks left, across batch ends.
struct BatchedEvaluator::Stream {
  using Clock = std::chrono::steady_clock;
  struct Job {
    std::span<const float> genomes;
    std::span<Evaluation> out;
    std::vector<EpisodeResult> members;  // K > 1: every member's result, genome-major
    size_t tasks = 0;                    // (genome, member) pairs
    size_t handed = 0;                   // tasks given to threads (under m)
    // Results written (or dropped by cancel), counted without m; the thread whose count
    // reaches `tasks` sets `complete` under m, which is what wait() and cancel() look at (the
    // job may be freed as soon as it is set).
    std::atomic<size_t> finished{0};
    bool complete = false;
    Clock::time_point first, last;  // first task handed, last result written
  };
  std::mutex m;
  std::condition_variable work_cv, done_cv;
  std::deque<std::unique_ptr<Job>> jobs;  // front: the oldest not waited for
  std::atomic<size_t> available{0};       // tasks not handed, over all jobs (read without m)
  bool stop = false;
  // Callers in wait() or cancel(). While there are none, a thread whose lanes are partly idle
  // with nothing queued sleeps instead of stepping a partly empty register (the idle lanes
  // cost their share of every step): the caller is then verifying, inserting or making the
  // next batch, and submit() or its next wait() wakes the thread. The lanes' episodes are the
  // same whenever they run, so this changes no result.
  int waiters = 0;
  Clock::time_point prev_done{};
  std::vector<std::thread> threads;

  // Under m: the next task, or {nullptr, 0}.
  std::pair<Job*, size_t> take() {
    for (auto& j : jobs) {
      if (j->handed < j->tasks) {
        if (j->handed == 0) j->first = Clock::now();
        available.fetch_sub(1, std::memory_order_relaxed);
        return {j.get(), j->handed++};
      }
    }
    return {nullptr, 0};
  }
  // Without m: n results of j written (acq_rel: the last one to count publishes every
  // thread's results to the waiter through m).
  void finish(Job* j, size_t n) {
    if (j->finished.fetch_add(n, std::memory_order_acq_rel) + n == j->tasks) {
      std::lock_guard lock(m);
      j->last = Clock::now();
      j->complete = true;
      done_cv.notify_all();
    }
  }
};

BatchedEvaluator::BatchedEvaluator(const SrbdWorld& world, int num_cells, int threads)
    : world_(world), num_cells_(num_cells), threads_(threads) {
  if (threads < 1) throw std::invalid_argument("evaluator: threads must be >= 1");
  if (num_cells < 1) throw std::invalid_argument("evaluator: cells must be >= 1");
  const SrbdSetup& setup = world.setup();
  const SrbdModel& model = world.model();
  const SrbdModelParameters& p = model.parameters();
  const Gait& g = model.gait();
  const ForceMapping& m = world.runner().mapping();
  auto k = std::make_unique<BatchedKernel>();
  k->n = p.num_feet;
  k->dt = f(p.options.dt_s);
  k->mass = f(p.mass);
  k->inv_mass = f(1.0 / p.mass);
  k->gravity = f(p.options.gravity);
  k->mu = f(p.options.mu);
  k->fn_min = f(p.options.normal_force_min);
  k->fn_max = f(p.options.normal_force_max);
  if (!(k->fn_min >= 0)) {
    // The projection zeroes an inactive foot through ft = mu fz = 0; a negative minimum would
    // let inactive feet pull.
    throw std::invalid_argument("batched evaluator: model.normal_force_min < 0 is not implemented");
  }
  if (!(p.options.mu >= 0)) {
    throw std::invalid_argument("batched evaluator: model.mu < 0 is not implemented");
  }
  k->k_foot = f(p.options.k_foot_s);
  for (int a = 0; a < 3; ++a) k->half[a] = f(p.options.box_half_extent[a]);
  k->unload = p.options.unload_outside_box;
  const Eigen::Matrix3d I_inv = p.inertia_body.inverse();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      k->I[3 * r + c] = f(p.inertia_body(r, c));
      k->I_inv[3 * r + c] = f(I_inv(r, c));
    }
  }
  for (int i = 0; i < k->n; ++i) {
    for (int a = 0; a < 3; ++a) k->nom[i][a] = f(p.nominal_foot_body[i][a]);
  }
  k->z_start = f(p.start_height);
  k->T = g.cycle_steps;
  k->swing = g.swing_steps;
  k->shape = world.runner().shape();
  k->P = k->shape.num_params();
  k->f0 = f(world.runner().baseline_normal_force());
  k->residual = f(m.residual);
  k->ft_scale = f(m.tangential_ratio * p.options.mu);
  k->att_kp = f(m.attitude_kp);
  k->att_kd = f(m.attitude_kd);
  k->attitude = m.attitude_kp > 0 || m.attitude_kd > 0;
  k->vertical = m.attitude_vertical && k->attitude;
  k->yaw_kd = f(m.yaw_kd);
  k->yaw_damper = m.yaw_kd > 0;
  k->h_kp = f(m.height_kp);
  k->h_kd = f(m.height_kd);
  k->rules = setup.rules;
  k->weights = setup.weights;
  k->num_cells = num_cells;
  k->legs = p.legs.enabled;
  for (int i = 0; k->legs && i < k->n; ++i) {
    const LegGeometry& g = p.legs.legs[i];
    BatchedKernel::Leg& l = k->leg[i];
    for (int a = 0; a < 3; ++a) {
      l.hip[a] = f(g.hip[a]);
      const double mid = 0.5 * (g.q_lower[a] + g.q_upper[a]);
      const double half = 0.5 * (g.q_upper[a] - g.q_lower[a]);
      if (!(half < 3.1)) {
        throw std::invalid_argument(
            "batched evaluator: model.legs = urdf needs joint ranges "
            "below 2 pi - 0.08 rad");
      }
      l.mid_c[a] = f(std::cos(mid));
      l.mid_s[a] = f(std::sin(mid));
      l.half_c[a] = f(std::cos(half));
      l.tau_max[a] = f(g.torque_max[a]);
    }
    l.hfe_x = f(g.hfe.x());
    l.hfe_z = f(g.hfe.z());
    l.thigh_x = f(g.thigh.x());
    l.thigh_z = f(g.thigh.z());
    l.shank_x = f(g.shank.x());
    l.shank_z = f(g.shank.z());
    l.lateral = f(g.lateral);
    l.radius = f(g.foot_radius);
    l.len2 = f(g.thigh2 + g.shank2);
    l.inv_2c = f(1.0 / (2.0 * g.knee_c));
    l.cpsi = f(g.knee_a / g.knee_c);
    l.spsi = f(g.knee_b / g.knee_c);
    l.knee_sign = f(g.knee_sign);
  }
  k->robust = setup.robust;
  k->max_delay = static_cast<int>(setup.robust.delay.hi);
  k->noise = setup.robust.noise_position.hi > 0 || setup.robust.noise_velocity.hi > 0 ||
             setup.robust.noise_angle.hi > 0 || setup.robust.noise_rate.hi > 0;
  if (k->rules.steps < 1) throw std::invalid_argument("batched evaluator: episode.steps < 1");

  const SrbdState s0 = model.initial_state();
  for (int i = 0; i < k->n; ++i) {
    if (s0.feet[i].position_world.z() != 0.0) {
      throw std::invalid_argument("batched evaluator: feet off the ground at the start");
    }
  }
  k->x0 = f(s0.p_world.x());
  k->y0 = f(s0.p_world.y());
  Lanes& in = k->init;
  std::memset(&in, 0, sizeof in);
  in.px = splat(f(s0.p_world.x()));
  in.py = splat(f(s0.p_world.y()));
  in.pz = splat(f(s0.p_world.z()));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) in.R[3 * r + c] = splat(f(s0.R_world_body(r, c)));
  }
  for (int i = 0; i < k->n; ++i) {
    in.foot_x[i] = splat(f(s0.feet[i].position_world.x()));
    in.foot_y[i] = splat(f(s0.feet[i].position_world.y()));
    in.next_x[i] = splat(f(s0.feet[i].next_foothold_world.x()));
    in.next_y[i] = splat(f(s0.feet[i].next_foothold_world.y()));
    in.phase[i] = splat_i(s0.feet[i].phase % g.cycle_steps);
    in.stance[i] = splat_i(s0.feet[i].stance ? -1 : 0);
  }
  k->derive(in, nullptr);
  kernel_ = std::move(k);
  stream_ = std::make_unique<Stream>();
  for (int t = 0; t < threads; ++t) {
    stream_->threads.emplace_back([this] {
      if (kernel_->robust.episodes > 1) {
        worker<true>();
      } else {
        worker<false>();
      }
    });
  }
}

BatchedEvaluator::~BatchedEvaluator() {
  cancel();
  {
    std::lock_guard lock(stream_->m);
    stream_->stop = true;
  }
  stream_->work_cv.notify_all();
  for (auto& t : stream_->threads) t.join();
}

int BatchedEvaluator::num_params() const {
  return kernel_->P;
}

int BatchedEvaluator::lanes() {
  return kLanes;
}

namespace {

// Lane l of `to` from a double state (a perturbed episode's start).
void set_state_lane(Lanes& to, const SrbdState& s0, int T, int l) {
  set_lane(to.px, l, f(s0.p_world.x()));
  set_lane(to.py, l, f(s0.p_world.y()));
  set_lane(to.pz, l, f(s0.p_world.z()));
  set_lane(to.vx, l, f(s0.v_world.x()));
  set_lane(to.vy, l, f(s0.v_world.y()));
  set_lane(to.vz, l, f(s0.v_world.z()));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) set_lane(to.R[3 * r + c], l, f(s0.R_world_body(r, c)));
  }
  set_lane(to.wx, l, f(s0.omega_body.x()));
  set_lane(to.wy, l, f(s0.omega_body.y()));
  set_lane(to.wz, l, f(s0.omega_body.z()));
  for (int i = 0; i < s0.num_feet; ++i) {
    set_lane(to.foot_x[i], l, f(s0.feet[i].position_world.x()));
    set_lane(to.foot_y[i], l, f(s0.feet[i].position_world.y()));
    set_lane(to.next_x[i], l, f(s0.feet[i].next_foothold_world.x()));
    set_lane(to.next_y[i], l, f(s0.feet[i].next_foothold_world.y()));
    to.phase[i][l] = s0.feet[i].phase % T;
    to.stance[i][l] = s0.feet[i].stance ? -1 : 0;
  }
}

// Lane l of the perturbed episode d (nominal: the nominal model's values).
void set_robust_lane(RobustLanes& r, const BatchedKernel& k, const SrbdModelParameters& p,
                     const Perturbation& d, int l) {
  const SrbdModelParameters q = perturbed_parameters(p, d);
  set_lane(r.inv_mass, l, f(1.0 / q.mass));
  set_lane(r.weight, l, f(q.mass * q.options.gravity));
  set_lane(r.i_scale, l, f(d.inertia_scale));
  set_lane(r.inv_i_scale, l, f(1.0 / d.inertia_scale));
  set_lane(r.mu, l, f(q.options.mu));
  for (int a = 0; a < 3; ++a) set_lane(r.half[a], l, f(q.options.box_half_extent[a]));
  set_lane(r.com_x, l, f(q.com_offset_body.x()));
  set_lane(r.com_y, l, f(q.com_offset_body.y()));
  set_lane(r.push_x, l, f(d.push_world.x()));
  set_lane(r.push_y, l, f(d.push_world.y()));
  r.push_begin[l] = d.push_begin;
  r.push_end[l] = d.push_end;
  set_lane(r.sd_pos, l, f(d.noise_position));
  set_lane(r.sd_vel, l, f(d.noise_velocity));
  set_lane(r.sd_ang, l, f(d.noise_angle));
  set_lane(r.sd_rate, l, f(d.noise_rate));
  r.noise_key[l] = static_cast<int32_t>(d.noise_key);
  r.delay[l] = d.delay;
  (void)k;
}

}  // namespace

void BatchedEvaluator::evaluate(std::span<const float> genomes, std::span<Evaluation> out) {
  {
    std::lock_guard lock(stream_->m);
    if (!stream_->jobs.empty()) {
      throw std::logic_error("batched evaluator: evaluate() while streamed batches are pending");
    }
  }
  submit(genomes, out);
  wait();
}

void BatchedEvaluator::submit(std::span<const float> genomes, std::span<Evaluation> out) {
  const size_t P = static_cast<size_t>(kernel_->P);
  if (genomes.size() != out.size() * P) {
    throw std::invalid_argument("evaluator: genome batch size mismatch");
  }
  auto job = std::make_unique<Stream::Job>();
  job->genomes = genomes;
  job->out = out;
  job->tasks = out.size() * static_cast<size_t>(kernel_->robust.episodes);
  job->complete = job->tasks == 0;
  if (kernel_->robust.episodes > 1) job->members.resize(job->tasks);
  {
    std::lock_guard lock(stream_->m);
    stream_->available.fetch_add(job->tasks, std::memory_order_relaxed);
    stream_->jobs.push_back(std::move(job));
  }
  stream_->work_cv.notify_all();
}

double BatchedEvaluator::wait() {
  Stream& st = *stream_;
  std::unique_ptr<Stream::Job> job;
  double busy_s = 0;
  {
    std::unique_lock lock(st.m);
    if (st.jobs.empty()) throw std::logic_error("batched evaluator: wait() without a batch");
    ++st.waiters;  // threads sleeping with partly idle lanes go on (see Stream::waiters)
    st.work_cv.notify_all();
    st.done_cv.wait(lock, [&] { return st.jobs.front()->complete; });
    --st.waiters;
    job = std::move(st.jobs.front());
    st.jobs.pop_front();
    if (job->tasks > 0) {
      busy_s =
          std::chrono::duration<double>(job->last - std::max(job->first, st.prev_done)).count();
      st.prev_done = job->last;
    }
  }
  const BatchedKernel& k = *kernel_;
  const int K = k.robust.episodes;
  if (K > 1) {
    for (size_t g = 0; g < job->out.size(); ++g) {
      const EpisodeResult r = combine_ensemble(
          std::span<const EpisodeResult>(job->members.data() + g * K, static_cast<size_t>(K)),
          k.rules, k.weights, k.robust.fitness, k.robust.fall);
      job->out[g] = {r.valid,     r.fitness, r.final_x, r.final_y,
                     r.final_yaw, r.heading, r.cell,    r.steps};
    }
  }
  return std::max(0.0, busy_s);
}

void BatchedEvaluator::cancel() {
  Stream& st = *stream_;
  std::unique_lock lock(st.m);
  // Tasks not handed out count as done; the lanes finish the episodes they run (at most one
  // episode length).
  for (auto& j : st.jobs) {
    const size_t left = j->tasks - j->handed;
    j->handed = j->tasks;
    st.available.fetch_sub(left, std::memory_order_relaxed);
    if (left > 0 && j->finished.fetch_add(left, std::memory_order_acq_rel) + left == j->tasks) {
      j->complete = true;
    }
  }
  ++st.waiters;  // threads sleeping with partly idle lanes finish their episodes
  st.work_cv.notify_all();
  st.done_cv.wait(lock, [&] {
    for (auto& j : st.jobs) {
      if (!j->complete) return false;
    }
    return true;
  });
  --st.waiters;
  st.jobs.clear();
}

template <bool kRobust>
void BatchedEvaluator::worker() {
  const BatchedKernel& k = *kernel_;
  Stream& st = *stream_;
  const size_t P = static_cast<size_t>(k.P);
  const int K = kRobust ? k.robust.episodes : 1;
  const SrbdModel& model = world_.model();
  const double dt_s = world_.setup().model.dt_s;
  FlushDenormals ftz;
  auto lanes = std::make_unique<Lanes>(k.init);
  std::unique_ptr<RobustLanes> rl;
  std::unique_ptr<Lanes> scratch;
  Perturbation nominal;
  if constexpr (kRobust) {
    scratch = std::make_unique<Lanes>(k.init);
    rl = std::make_unique<RobustLanes>();
    std::memset(rl.get(), 0, sizeof(RobustLanes));
    for (int l = 0; l < kLanes; ++l) set_robust_lane(*rl, k, model.parameters(), nominal, l);
  }
  std::vector<Slot> w(P);
  Stream::Job* job[kLanes] = {};  // null: the lane is idle
  int genome[kLanes] = {};
  int member[kLanes] = {};
  int active = 0;
  // An idle lane stands still with zero weights until it gets a task.
  const auto make_idle = [&](int l) {
    copy_lane(*lanes, k.init, l);
    job[l] = nullptr;
    if constexpr (kRobust) set_robust_lane(*rl, k, model.parameters(), nominal, l);
    for (size_t j = 0; j < P; ++j) set_lane(w[j].v, l, 0.0f);
  };
  const auto start = [&](int l, Stream::Job* jb, size_t ti) {
    copy_lane(*lanes, k.init, l);
    job[l] = jb;
    const size_t gi = ti / static_cast<size_t>(K);
    genome[l] = static_cast<int>(gi);
    member[l] = static_cast<int>(ti % static_cast<size_t>(K));
    const float* g = jb->genomes.data() + gi * P;
    for (size_t j = 0; j < P; ++j) set_lane(w[j].v, l, g[j]);
    if constexpr (kRobust) {
      const Perturbation d = draw_perturbation(
          k.robust, genome_seed(std::span<const float>(g, P), k.robust.seed), member[l], dt_s);
      set_robust_lane(*rl, k, model.parameters(), d, l);
      if (!d.nominal) {
        // Derived on a copy, only lane l taken: the other lanes keep their numbers bit for
        // bit (another instantiation of derive may round differently).
        *scratch = *lanes;
        set_state_lane(*scratch, perturbed_initial_state(model, d), k.T, l);
        k.derive<0, true>(*scratch, rl.get());
        copy_lane(*lanes, *scratch, l);
      }
    }
    ++active;
  };
  for (int l = 0; l < kLanes; ++l) make_idle(l);
  // Results written since the last exchange with the queue, and the lanes they freed (reset by
  // start() or, without a task, by make_idle()).
  Stream::Job* finished[kLanes];
  int num_finished = 0;
  uint32_t freed = 0;
  // Tasks taken from the queue ahead of the lanes' need: a lane whose episode ends starts the
  // next one from here, so m is taken about once per kReserve episodes instead of once per
  // step with an episode end (the lock and its cache line were 1-2 % of a jump run). A task is
  // still handed once, oldest batch first, and its result goes to its index: no result changes.
  constexpr int kReserve = 4;
  std::pair<Stream::Job*, size_t> reserve[kReserve];
  int reserve_head = 0, reserve_end = 0;  // reserve[reserve_head .. reserve_end) not started
  // Reports the finished results and gives idle lanes tasks; with no task at all, or with
  // lanes left idle while no caller waits (Stream::waiters), sleeps until a batch is queued or
  // a caller waits. Returns false when the evaluator stops.
  const auto exchange = [&]() -> bool {
    for (int f = 0; f < num_finished;) {
      Stream::Job* jb = finished[f];
      size_t n = 0;
      for (; f < num_finished && finished[f] == jb; ++f) ++n;
      st.finish(jb, n);
    }
    num_finished = 0;
    std::pair<Stream::Job*, size_t> got[kLanes];
    int num_got = 0;
    int idle[kLanes];
    int num_idle = 0;
    for (int l = 0; l < kLanes; ++l) {
      if (!job[l]) idle[num_idle++] = l;
    }
    while (num_got < num_idle && reserve_head < reserve_end)
      got[num_got++] = reserve[reserve_head++];
    if (num_got < num_idle || active + num_got == 0) {
      std::unique_lock lock(st.m);
      for (;;) {
        if (st.stop) return false;
        while (num_got < num_idle) {
          const auto t = st.take();
          if (!t.first) break;
          got[num_got++] = t;
        }
        const int busy = active + num_got;
        if (busy == kLanes) {
          reserve_head = reserve_end = 0;
          while (reserve_end < kReserve) {
            const auto t = st.take();
            if (!t.first) break;
            reserve[reserve_end++] = t;
          }
          break;
        }
        if (busy > 0 && st.waiters > 0) break;
        st.work_cv.wait(lock);
      }
    }
    for (int i = 0; i < num_got; ++i) {
      start(idle[i], got[i].first, got[i].second);
      freed &= ~(1u << idle[i]);
    }
    for (; freed; freed &= freed - 1) make_idle(__builtin_ctz(freed));  // no task for them
    return true;
  };
  // episode.fall_margin_steps: a lane that finished its episode upright keeps running until
  // margin_end only to see whether it falls; its result waits in pending.
  uint32_t in_margin = 0;
  int margin_end[kLanes] = {};
  EpisodeResult pending[kLanes];
  const auto emit = [&](int l, const EpisodeResult& e) {
    Stream::Job* jb = job[l];
    if constexpr (kRobust) {
      jb->members[static_cast<size_t>(genome[l]) * K + member[l]] = e;
    } else {
      jb->out[static_cast<size_t>(genome[l])] = {e.valid,     e.fitness, e.final_x, e.final_y,
                                                 e.final_yaw, e.heading, e.cell,    e.steps};
    }
    finished[num_finished++] = jb;
    --active;
    job[l] = nullptr;
    freed |= 1u << l;
  };
  const auto finish_margin = [&](int l, bool fell) {
    EpisodeResult e = pending[l];
    if (fell) {
      e.sums.fallen_steps = 1;  // as run_episode: counted once
      e.fitness = episode_fitness_with_heading(e.sums, e.final_x, e.final_y, e.heading,
                                               k.rules.steps, k.weights);
    }
    in_margin &= ~(1u << l);
    emit(l, e);
  };
  VI invalid, terminated;
  // ANYmal's shape (4 feet, 5 hidden) unrolled; any other shape through the general loop.
  const bool anymal = k.n == 4 && k.shape.num_hidden == 5;
  for (;;) {
    if (num_finished > 0 || active == 0 ||
        (active < kLanes && st.available.load(std::memory_order_relaxed) > 0)) {
      if (!exchange()) return;
    }
    uint32_t done = anymal ? k.step<4, 5, kRobust>(*lanes, rl.get(), w.data(), invalid, terminated)
                           : k.step<0, 0, kRobust>(*lanes, rl.get(), w.data(), invalid, terminated);
    while (done) {
      const int l = __builtin_ctz(done);
      done &= done - 1;
      if (!job[l]) {  // an idle lane reaching the episode length: restart it
        copy_lane(*lanes, k.init, l);
        continue;
      }
      const Lanes& s = *lanes;
      if (in_margin & (1u << l)) {  // ended early within the margin: non-finite or a rule
        finish_margin(l, lane(invalid, l) || lane(s.s_fallen, l) > 0);
        continue;
      }
      EpisodeResult e;
      e.steps = lane(s.steps, l);
      if (!lane(invalid, l)) {
        EpisodeSums& sums = e.sums;
        sums.steps = e.steps;
        sums.xx = lane(s.s_xx, l);
        sums.yy = lane(s.s_yy, l);
        sums.xy = lane(s.s_xy, l);
        sums.cos_yaw = lane(s.s_cos, l);
        sums.sin_yaw = lane(s.s_sin, l);
        sums.tilt2 = lane(s.s_tilt2, l);
        sums.height2 = lane(s.s_height2, l);
        sums.box = lane(s.s_box, l);
        sums.fallen_steps = lane(s.s_fallen, l);
        sums.lost_steps = lane(terminated, l) ? k.rules.steps - e.steps : 0;
        e.valid = true;
        e.terminated = lane(terminated, l) != 0;
        e.final_x = static_cast<double>(lane(s.px, l)) - k.x0;
        e.final_y = static_cast<double>(lane(s.py, l)) - k.y0;
        e.final_yaw = std::atan2(static_cast<double>(lane(s.R[3], l)), lane(s.R[0], l));
        e.heading = std::atan2(e.final_y, e.final_x);
        e.cell = heading_cell(e.heading, k.num_cells);
        e.fitness = episode_fitness_with_heading(sums, e.final_x, e.final_y, e.heading,
                                                 k.rules.steps, k.weights);
        if (k.rules.fall_margin_steps > 0 && !lane(terminated, l) && sums.fallen_steps == 0) {
          pending[l] = e;
          margin_end[l] = e.steps + k.rules.fall_margin_steps;
          in_margin |= 1u << l;
          continue;
        }
      }
      emit(l, e);
    }
    for (uint32_t m = in_margin; m;) {
      const int l = __builtin_ctz(m);
      m &= m - 1;
      if (lane(lanes->steps, l) >= margin_end[l]) finish_margin(l, lane(lanes->s_fallen, l) > 0);
    }
  }
}

}  // namespace evoloco
