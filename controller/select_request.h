// What evoloco-select was asked to send: the options of the program and the POLICY_SELECT /
// SIM_CONTROL request they describe, checked (errors name the option).
#pragma once

#include <evoloco/policy_select_t.hpp>

#include <string>

#include "core/config/config.h"

namespace evoloco {

/// One evoloco-select invocation, parsed.
struct SelectRequest {
  std::string command;    ///< stand, walk, goto, stop, damp, reset; "" with --wait-mode only
  policy_select_t msg{};  ///< the POLICY_SELECT to send (seq and utime set when sent)
  bool reset = false;     ///< send SIM_CONTROL COMMAND_RESET instead
  int wait_mode = -1;     ///< controller_status_t mode to wait for; -1: do not wait
  double timeout_s = 10;  ///< --wait-mode gives up after this
  int repeat = 3;         ///< sends, 20 ms apart
  std::string what;       ///< "walk heading 45 deg", for the printed line
};

/// Declares --command, --heading, --cell, --x, --y, --yaw, --repeat, --wait-mode, --timeout-s.
void add_select_options(po::options_description& options);
/// The request the parsed options describe; Config::fail (naming the option) when inconsistent.
SelectRequest select_request(const Config& cfg);
/// "idle", "stand-up", "stand", "walk", "stop", "damp"; "no status" for anything else.
const char* controller_mode_name(int mode);

}  // namespace evoloco
