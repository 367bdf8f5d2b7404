#include "viewer/replay_command.h"

#include <cstdio>
#include <string>

#include "core/config/config.h"
#include "core/robot/robot_model.h"
#include "logger/log_commands.h"
#include "viewer/replay_page.h"

namespace evoloco {

int log_view_command(int argc, const char* const* argv) {
  using po::value;
  Config cfg("evoloco-log view",
             "writes one self-contained HTML page that replays the log in 3D: the robot from "
             "its URDF, the SRBD reference as a ghost, footholds and swing targets, contact "
             "forces, the path, the controller's mode, cell and faults, and the archive map. "
             "three.js is inlined; the page opens from the file with no server. Robot states "
             "are downsampled to --rate_hz frames per second of log time (docs/viewer.md).");
  add_log_option(cfg);
  cfg.options().add_options()                                                             //
      ("out", value<std::string>(), "the page to write, e.g. replay.html")                //
      ("rate_hz", value<double>()->default_value(30.0), "frames per second of log time")  //
      ("robot", value<std::string>()->default_value("config/robots/anymal.ini"),
       "robot description (URDF, trunk, feet)")  //
      ("archive", value<std::string>()->default_value(""),
       "archive file for the archive map; empty: the log's newest EVOLOCO_ARCHIVE, if any")  //
      ("title", value<std::string>()->default_value(""), "page title");
  if (!cfg.parse(argc, argv)) return 0;
  if (!cfg.has("out")) throw ConfigError("evoloco-log view: --out PAGE.html is required");
  ReplayPageOptions options;
  options.rate_hz = cfg.get_in_range<double>("rate_hz", 0.1, 1000);
  if (!cfg.get<std::string>("archive").empty()) options.archive_file = cfg.get_path("archive");
  options.title = cfg.get<std::string>("title");
  const auto robot = RobotModel::load(resolve_project_path(cfg.get_path("robot")));
  const std::string out = cfg.get<std::string>("out");
  const auto s = write_replay_page(log_path(cfg), robot, out, options);
  std::printf(
      "wrote %s: %lld frames at %g per s from %lld robot states, %.3f..%.3f s; %lld SRBD "
      "references, %lld controller statuses; archive map: %s\n",
      out.c_str(), s.frames, options.rate_hz, s.states, s.first_time_s, s.last_time_s, s.references,
      s.statuses,
      s.archive_source.empty()
          ? "none"
          : (std::to_string(s.archive_cells) + " cells (" + s.archive_source + ")").c_str());
  if (s.undecodable > 0) {
    std::fprintf(stderr,
                 "evoloco-log view: warning: %lld messages did not decode and were skipped\n",
                 s.undecodable);
  }
  if (s.log_error) {
    std::fprintf(stderr, "evoloco-log view: error: %s (the page holds the events before it)\n",
                 s.log_error->c_str());
    return 1;
  }
  return 0;
}

}  // namespace evoloco
