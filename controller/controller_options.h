#pragma once
/// @file
/// The controller's options (INI sections control, impedance, wbik, reference, faults), shared by
/// the process, the batch tracker, `evoloco-log verify` and tests; and the process's own options
/// (robot.file, archive, the loop mode, real-time and timing settings). config/controller.ini
/// documents every key.
#include <optional>
#include <string>

#include "controller/controller.h"
#include "controller/controller_node.h"
#include "core/config/config.h"
#include "core/timing/realtime.h"

namespace evoloco {

/// Adds the control law's options; robot.file is added by the caller (the tracker shares it with
/// the simulator) or by add_controller_process_options().
void add_controller_options(po::options_description& options);
/// Reads and range-checks them for this robot (per-joint gains: one value, one per joint of a leg
/// repeated over the legs, or one per joint).
ControllerParams controller_params(const Config& config, const RobotModel& robot,
                                   const std::string& robot_file);

/// What evoloco-controller reads besides ControllerParams.
struct ControllerProcessSettings {
  std::string robot_file;    ///< resolved: relative to the config file, else the project
  std::string archive_file;  ///< loaded at start; empty: wait for EVOLOCO_ARCHIVE
  bool auto_stand = false;   ///< stand up as soon as the first robot state arrives
  std::string mode_name;     ///< control.mode as given (real-time, lockstep, state-triggered)
  ControllerNodeOptions node;
  RealtimeRequest realtime;
  std::string timing_report;  ///< file for the per-tick timing figures at exit; empty: none
};

/// Adds everything evoloco-controller reads: add_controller_options(), robot.file, archive,
/// control.mode and the loop's timeouts and rates, realtime.*, timing.* (not the bus options).
void add_controller_process_options(po::options_description& options);
/// Reads and range-checks the process settings added by add_controller_process_options().
ControllerProcessSettings controller_process_settings(const Config& config);

/// Applies the start-up settings to a new controller as the process does: loads the archive
/// file (returned, for the caller's message) and requests a stand when auto_stand.
std::optional<archive_t> start_controller(Controller& controller,
                                          const ControllerProcessSettings& settings);

}  // namespace evoloco
