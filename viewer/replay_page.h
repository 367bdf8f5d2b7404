#pragma once
// Replays: an LCM log turned into one self-contained page (page_builder.h) that plays, pauses
// and scrubs the run at any speed. The robot states are downsampled to the display rate
// (FrameSampler); each frame carries the newest SRBD reference and controller status.
//
//   const auto s = write_replay_page("walk.lcmlog", robot, "replay.html", {.rate_hz = 30});
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/robot/robot_model.h"

namespace evoloco {

struct ReplayPageOptions {
  double rate_hz = 30;  // frames per second of log time
  std::string state_channel = "ROBOT_STATE";
  std::string reference_channel = "SRBD_REFERENCE";
  std::string status_channel = "CONTROLLER_STATUS";
  std::string archive_channel = "EVOLOCO_ARCHIVE";
  std::filesystem::path archive_file;  // drawn as the archive map; "" -> the log's newest archive
  std::string title;                   // "" -> "evoloco replay: <log file name>"
};

struct ReplayPageSummary {
  long long states = 0;       // robot states in the log
  long long frames = 0;       // frames in the page
  long long references = 0;   // SRBD references
  long long statuses = 0;     // controller statuses
  long long undecodable = 0;  // messages on the four channels that did not decode
  double first_time_s = 0;    // s, robot clock of the first and last frame
  double last_time_s = 0;
  int archive_cells = 0;                 // filled cells drawn in the archive map
  std::string archive_source;            // "file ...", "log", or "" when none
  std::optional<std::string> log_error;  // truncated/corrupt log: the frames before it are kept
  nlohmann::json data;                   // the page's config (replay mode)
};

class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads the log into the page's config. Throws ReplayError when the log has no robot state,
/// LogError when it cannot be opened, ArchiveError for a bad archive file.
ReplayPageSummary read_replay(const std::filesystem::path& log, const RobotModel& robot,
                              const ReplayPageOptions& options);

/// read_replay, then writes the page to `out` (a temporary file renamed into place, so an
/// existing page is never half-overwritten). Throws ReplayError when it cannot be written.
ReplayPageSummary write_replay_page(const std::filesystem::path& log, const RobotModel& robot,
                                    const std::filesystem::path& out,
                                    const ReplayPageOptions& options);

}  // namespace evoloco
