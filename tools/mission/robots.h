#pragma once
// The robots a mission runs on: the controller and the ODE simulator coupled in this process
// (deterministic, as evoloco-track), or a running stack over LCM.
#include <evoloco/controller_status_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <memory>

#include "controller/controller.h"
#include "core/transport/lcm_bus.h"
#include "simulator/simulator.h"
#include "tools/mission/mission.h"

namespace evoloco {

/// Controller and simulator in one process, tick by tick (the simulator's truth as the pose).
class InProcessRobot : public MissionRobot {
 public:
  InProcessRobot(const RobotModel& robot, const SimulatorParams& sim_params,
                 const ControllerParams& ctrl_params, const archive_t& archive);
  void request(const policy_select_t& request) override;
  bool advance(double dt_s) override;
  double time_s() const override { return ticks_ * dt_s_; }
  Eigen::Vector3d trunk_world() const override;
  double trunk_yaw_rad() const override;
  int8_t mode() const override { return ctrl_.mode(); }
  int8_t goal_state() const override { return ctrl_.status().goal_state; }
  bool fallen() const override { return sim_.fallen(); }
  std::string status_text() const override;
  bool reset() override;
  const Controller& controller() const { return ctrl_; }
  const Simulator& simulator() const { return sim_; }

 private:
  Simulator sim_;
  Controller ctrl_;
  double dt_s_;
  int physics_per_tick_;
  long long ticks_ = 0;
};

/// A running stack over LCM: POLICY_SELECT and SIM_CONTROL out, ROBOT_STATE and
/// CONTROLLER_STATUS in; the robot's clock is ROBOT_STATE's utime.
class LiveRobot : public MissionRobot {
 public:
  /// Waits up to wait_s for the first state and status.
  LiveRobot(LcmBus& bus, double wait_s);
  void request(const policy_select_t& request) override;
  bool advance(double dt_s) override;
  double time_s() const override { return time_s_; }
  Eigen::Vector3d trunk_world() const override;
  double trunk_yaw_rad() const override;
  int8_t mode() const override { return status_.mode; }
  int8_t goal_state() const override { return status_.goal_state; }
  bool fallen() const override { return (state_.flags & robot_state_t::FLAG_FALLEN) != 0; }
  std::string status_text() const override;
  bool reset() override;

 private:
  bool pump(double wall_timeout_s);
  LcmBus& bus_;
  std::vector<LcmBus::Subscription> subs_;
  robot_state_t state_{};
  controller_status_t status_{};
  bool have_state_ = false, have_status_ = false;
  double time_s_ = 0;
  int64_t seq_ = 0;
};

}  // namespace evoloco
