// evoloco-track: tracks every filled cell of an archive on the ODE full-body robot, with the
// controller and the simulator coupled in this process, and writes DIR/tracking.json,
// DIR/tracking.csv and (with scripts/plot-tracking) the figure.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "tools/tracking/batch_tracker.h"
#include "tools/tracking/track_setup.h"
#include "tools/tracking/tracking_files.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-track", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-track",
                        "tracks every filled archive cell on the ODE robot (controller and "
                        "simulator in one process) and writes DIR/tracking.json",
                        "config/track.ini");
    evoloco::add_track_options(cfg.options(), "out/track", "cells tracked in parallel");
    cfg.options().add_options()("trace", po::value<bool>()->default_value(false),
                                "also write DIR/trace/cell_NNN.csv: reference and robot trunk at "
                                "100 Hz");
    if (!cfg.parse(argc, argv)) return 0;
    const evoloco::TrackSetup setup = evoloco::track_setup(cfg);
    const evoloco::archive_t& archive = setup.archive;
    evoloco::TrackOptions opt;
    opt.walk_s = setup.walk_s;
    opt.physics_per_tick = setup.physics_per_tick;
    const bool trace = cfg.get<bool>("trace");
    if (trace)
      opt.trace_every = std::max(1, static_cast<int>(std::lround(0.01 / setup.ctrl_params.dt_s)));
    const std::vector<int> cells = evoloco::select_cells(cfg, archive);
    const bool closed = setup.ctrl_params.closed_loop;
    std::printf(
        "evoloco-track: archive %s (%s, %d filled cells), tracking %zu cells for %.1f s "
        "each on %d threads, %s loop\n",
        archive.archive_id.c_str(), archive.gait.c_str(),
        static_cast<int>(std::count_if(archive.cells.begin(), archive.cells.end(),
                                       [](const auto& c) { return c.filled; })),
        cells.size(), opt.walk_s, setup.threads, closed ? "closed" : "open");
    std::fflush(stdout);

    const auto results =
        evoloco::track_cells(setup, cells, opt, [&](int done, const evoloco::CellTracking& r) {
          std::printf(
              "  [%3d/%zu] cell %3d  %s  srbd (%+.2f, %+.2f)  robot (%+.2f, %+.2f)  "
              "err %.2f  heading %.1f deg%s%s\n",
              done, cells.size(), r.cell, r.fell ? "FELL " : "ok   ", r.srbd_x, r.srbd_y, r.robot_x,
              r.robot_y, r.position_error_ratio, r.heading_error_deg, r.fault.empty() ? "" : "  ",
              r.fault.c_str());
          std::fflush(stdout);
        });

    const evoloco::TrackingSummary s = evoloco::summarise(results);
    const std::filesystem::path json = setup.out_dir / "tracking.json";
    evoloco::write_json_file(
        json, evoloco::tracking_json({setup.archive_path.string(), archive.archive_id, archive.gait,
                                      closed, opt.walk_s},
                                     s, results));
    if (trace) {
      evoloco::write_traces(setup.out_dir / "trace", results);
      std::printf("  wrote %zu traces to %s\n", results.size(), (setup.out_dir / "trace").c_str());
    }
    std::printf(
        "evoloco-track: %d/%d cells tracked without falling, median position error "
        "ratio %.3f, median heading error %.1f deg, controller compute p50 %.1f us p99 "
        "%.1f us\n  wrote %s\n",
        s.tracked, s.cells, s.median_position_error_ratio, s.median_heading_error_deg,
        s.compute_p50_us, s.compute_p99_us, json.c_str());
    return 0;
  });
}
