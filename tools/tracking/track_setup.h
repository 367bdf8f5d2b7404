#pragma once
/// @file
/// What evoloco-track and evoloco-robustness share around the batch tracker: their common
/// options (the simulator's and the controller's, archive, out, cells, walk_s, threads), the
/// setup those options describe, the cell selection, and writing a JSON document atomically.
#include <evoloco/archive_t.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "controller/controller.h"
#include "core/config/config.h"
#include "core/robot/robot_model.h"
#include "simulator/simulator.h"
#include "tools/tracking/batch_tracker.h"

namespace evoloco {

/// Adds the simulator's and the controller's options, archive, out (default `default_out`),
/// cells ("all" or a list of cell indices), walk_s and threads.
void add_track_options(po::options_description& options, const std::string& default_out,
                       const std::string& threads_help);

/// The archive, the robot, both parameter sets and the run's settings, read and checked.
struct TrackSetup {
  std::filesystem::path archive_path;
  archive_t archive;
  RobotModel robot;
  SimulatorParams sim_params;
  ControllerParams ctrl_params;
  std::filesystem::path out_dir;  ///< created
  double walk_s = 10.0;           ///< s of walking per cell
  int physics_per_tick = 1;       ///< simulator steps per controller tick
  int threads = 1;
};
TrackSetup track_setup(const Config& cfg);

/// The cells `cells` names: "all" gives every stride-th filled cell, a list must name filled
/// cells (ConfigError naming the cell otherwise).
std::vector<int> select_cells(const Config& cfg, const archive_t& archive, int stride = 1);

/// Tracks `cells` on setup.threads threads (track_cell() each); results in the order of
/// `cells`. on_done(done, result) is called under a lock as each cell finishes.
std::vector<CellTracking> track_cells(
    const TrackSetup& setup, const std::vector<int>& cells, const TrackOptions& options,
    const std::function<void(int done, const CellTracking& result)>& on_done);

/// Writes `doc` (2-space indented, newline-terminated) to PATH.tmp, then renames it to PATH,
/// so a reader never sees half a file.
void write_json_file(const std::filesystem::path& path, const nlohmann::ordered_json& doc);
void write_json_file(const std::filesystem::path& path, const nlohmann::json& doc);

}  // namespace evoloco
