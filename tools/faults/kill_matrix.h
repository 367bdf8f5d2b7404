#pragma once
// The kill matrix: the stack (simulator, controller, logger under evoloco-launch) walks in real
// time; each process in turn is killed with SIGKILL, and what the others do is measured:
//   simulator  -> the controller reports a stale state (CONTROLLER_STATUS FAULT_STALE_STATE);
//   controller -> the robot damps (ROBOT_STATE FLAG_WATCHDOG);
//   logger     -> nobody else notices; its log stays readable up to its last complete event;
//   launcher   -> its children stop (PR_SET_PDEATHSIG), none is left running.
// The launcher restarts the first three (their on_exit is restart in the generated config);
// after each restart the robot is stood up and walked again on request. Detection times are
// taken at a probe on the bus (arrival of the first flagged message after the kill).
#include <filesystem>
#include <string>
#include <vector>

namespace evoloco {

struct KillOptions {
  std::filesystem::path bin_dir;     ///< evoloco-launch, -simulator, -controller, -logger
  std::filesystem::path source_dir;  ///< config/*.ini
  std::filesystem::path work_dir;    ///< launch config, logs, process output
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  std::string channel_suffix;
  std::string archive;         ///< archive to walk (required)
  double walk_s = 2;           ///< s of walking before each kill
  int fifo_priority = 0;       ///< simulator and controller; 0: normal scheduling
  double step_timeout_s = 15;  ///< s for each wait (start-up, detection, restart, stand-up)
  std::vector<std::string> targets{"simulator", "controller", "logger", "launcher"};
};

struct KillResult {
  std::string target;
  bool killed = false;
  double detect_ms = -1;    ///< first flagged message after the kill (-1: not seen)
  std::string detected_by;  ///< "controller: stale state", "robot: watchdog", ...
  /// Disturbance elsewhere: the robot's watchdog / the controller's stale fault seen after a
  /// kill that should not cause them (logger), -1 when not seen.
  double unexpected_watchdog_ms = -1, unexpected_stale_ms = -1;
  bool restarted = false;     ///< a new process of the same name was started by the launcher
  double restart_ms = -1;     ///< kill to the launcher's "started" line being read
  bool walked_again = false;  ///< stood and walked again on request after the restart
  /// Logger: the killed logger's file, its complete events, and where reading stopped.
  std::string log_file;
  long long log_events = -1, log_valid_bytes = -1, log_file_bytes = -1;
  std::string log_error;  ///< the reader's text for a truncated last event, "" for a clean end
  /// Launcher: its children all exited, how long after the kill, and how.
  bool children_exited = false;
  double children_exit_ms = -1;
  std::string children_status;  ///< "simulator signal 15, controller exit 0, ..."
  std::string error;            ///< non-empty: the step could not be carried out
};

struct KillRun {
  std::vector<KillResult> results;
  std::string launcher_log;  ///< path of the launcher's output
  std::string error;         ///< the whole run failed (start-up)
};

/// Runs the matrix. Needs multicast (a private network namespace) and the programs in bin_dir.
KillRun run_kill_matrix(const KillOptions& options);

/// Markdown table, one row per target.
std::string kill_table(const KillRun& run);

}  // namespace evoloco
