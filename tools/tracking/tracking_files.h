#pragma once
/// @file
/// evoloco-track's outputs: DIR/tracking.json (the summary and one record per cell; schema in
/// docs/controller.md) and, with --trace, DIR/trace/cell_NNN.csv (reference and robot trunk).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/tracking/batch_tracker.h"

namespace evoloco {

/// What tracking.json says about the run besides the results.
struct TrackingRun {
  std::string archive;     ///< the archive file as given
  std::string archive_id;  ///< its id
  std::string gait;
  bool closed_loop = false;
  double walk_s = 0;  ///< s of walking per cell
};

/// The tracking.json document. Numbers carry 6 significant digits (what the file always held).
nlohmann::ordered_json tracking_json(const TrackingRun& run, const TrackingSummary& summary,
                                     const std::vector<CellTracking>& results);

/// DIR/cell_NNN.csv per result: t_s, then reference and robot trunk position and roll, pitch,
/// yaw (m, rad, world), one row per recorded tick.
void write_traces(const std::filesystem::path& dir, const std::vector<CellTracking>& results);

}  // namespace evoloco
