#pragma once
// The controller's options (INI sections control, impedance, wbik, reference, faults), shared by
// the process, the batch tracker and tests. config/controller.ini documents every key.
#include "controller/controller.h"
#include "core/config/config.h"

namespace evoloco {

// Adds the options; robot.file is added by the caller (the tracker shares it with the simulator).
void add_controller_options(po::options_description& options);
// Reads and range-checks them for this robot (per-joint gains: one value, one per joint of a leg
// repeated over the legs, or one per joint).
ControllerParams controller_params(const Config& config, const RobotModel& robot,
                                   const std::string& robot_file);

}  // namespace evoloco
