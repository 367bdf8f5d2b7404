#include "logger/pd_hold_producer.h"

namespace evoloco {

joint_command_t pd_hold_command(const robot_state_t& state, const PdHoldParams& params) {
  joint_command_t c{};
  c.utime = state.utime;
  c.seq = state.seq;
  c.state_seq = state.seq;
  c.mode = joint_command_t::MODE_IMPEDANCE;
  c.num_joints = state.num_joints;
  const auto n = static_cast<size_t>(state.num_joints);
  c.tau_ff.resize(n);
  c.q_des.resize(n);
  c.qd_des.assign(n, 0.0);
  c.kp.assign(n, 0.0);
  c.kd.assign(n, 0.0);
  for (size_t i = 0; i < n && i < state.q.size() && i < state.qd.size(); ++i) {
    const double hold = i < params.q_hold.size() ? params.q_hold[i] : 0.0;
    c.q_des[i] = hold;
    c.tau_ff[i] = params.kp * (hold - state.q[i]) - params.kd * state.qd[i];
  }
  return c;
}

}  // namespace evoloco
