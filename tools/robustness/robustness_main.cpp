// evoloco-robustness: walks archive cells on the ODE robot under a fixed list of perturbation
// scenarios (pushes, payloads, friction, sensor noise, state delay, lost commands), open and
// closed loop, and writes DIR/robustness.json, a table, and (scripts/plot-robustness) a figure.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "tools/robustness/robustness_options.h"
#include "tools/robustness/robustness_suite.h"
#include "tools/tracking/track_setup.h"
#include "tools/tracking/tracking_files.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-robustness", [&] {
    evoloco::Config cfg("evoloco-robustness",
                        "walks archive cells on the ODE robot (controller and simulator in one "
                        "process, as evoloco-track) under a fixed list of perturbation scenarios, "
                        "open and/or closed loop; writes DIR/robustness.json and prints a table",
                        "config/track.ini");
    evoloco::add_track_options(cfg.options(), "out/robustness", "walks in parallel");
    evoloco::add_robustness_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;
    const std::vector<evoloco::Scenario> all = evoloco::robustness_scenarios();
    if (cfg.get<bool>("list-scenarios")) {
      for (const auto& s : all)
        std::printf("%-20s %-36s evoloco-simulator %s\n", s.name.c_str(), s.description.c_str(),
                    s.simulator_args.c_str());
      return 0;
    }
    const evoloco::TrackSetup setup = evoloco::track_setup(cfg);
    const evoloco::archive_t& archive = setup.archive;
    const evoloco::RobustnessOptions o = evoloco::robustness_options(cfg, setup, all);
    const size_t walks = o.cells.size() * o.scenarios.size() * o.closed_loop.size();
    std::printf(
        "evoloco-robustness: archive %s (%s), %zu cells x %zu scenarios x %zu loops = %zu walks "
        "of %.1f s on %d threads\n",
        archive.archive_id.c_str(), archive.gait.c_str(), o.cells.size(), o.scenarios.size(),
        o.closed_loop.size(), walks, o.walk.walk_s, o.threads);
    std::fflush(stdout);
    const auto t0 = std::chrono::steady_clock::now();
    const auto results = evoloco::run_robustness(
        setup.robot, setup.sim_params, setup.ctrl_params, archive, o, [&](int done, int total) {
          if (done % 10 == 0 || done == total) {
            const double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::fprintf(stderr, "\r  %d/%d walks, %.0f s, about %.0f s left   ", done, total, s,
                         s / done * (total - done));
            if (done == total) std::fprintf(stderr, "\n");
          }
        });
    nlohmann::json doc = evoloco::robustness_json(results, o.scenarios);
    doc["archive"] = setup.archive_path.string();
    doc["archive_id"] = archive.archive_id;
    doc["gait"] = archive.gait;
    doc["walk_s"] = o.walk.walk_s;
    doc["seed"] = o.seed;
    doc["cell_list"] = o.cells;
    doc["closed_loop_scheme"] = cfg.get<std::string>("reference.closed_loop_scheme");
    doc["closed_loop_channels"] = cfg.get<std::string>("reference.closed_loop_channels");
    doc["closed_loop_gain"] = setup.ctrl_params.closed_loop_gain;
    const fs::path json = setup.out_dir / "robustness.json";
    evoloco::write_json_file(json, doc);
    if (o.walk.trace_every > 0) {
      for (const auto& r : results)
        evoloco::write_traces(setup.out_dir / "trace" / (r.scenario + "-" + r.loop), r.cells);
      std::printf("  wrote %zu traces to %s\n", walks, (setup.out_dir / "trace").c_str());
    }
    std::cout << evoloco::robustness_table(results, o.scenarios);
    std::printf("evoloco-robustness: %.0f s; wrote %s (figure: scripts/plot-robustness %s)\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                json.c_str(), setup.out_dir.c_str());
    return 0;
  });
}
