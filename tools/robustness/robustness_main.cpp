// evoloco-robustness: walks archive cells on the ODE robot under a fixed list of perturbation
// scenarios (pushes, payloads, friction, sensor noise, state delay, lost commands), open and
// closed loop, and writes DIR/robustness.json, a table, and (scripts/plot-robustness) a figure.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "controller/controller_options.h"
#include "tools/robustness/robustness_suite.h"
#include "core/archive/archive_file.h"
#include "simulator/simulator_options.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-robustness", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-robustness",
                        "walks archive cells on the ODE robot (controller and simulator in one "
                        "process, as evoloco-track) under a fixed list of perturbation scenarios, "
                        "open and/or closed loop; writes DIR/robustness.json and prints a table",
                        "config/track.ini");
    evoloco::add_simulator_options(cfg.options());
    evoloco::add_controller_options(cfg.options());
    cfg.options().add_options()("archive", po::value<std::string>(),
                                "archive file (archive.lcmbin)")(
        "out", po::value<std::string>()->default_value("out/robustness"), "output directory")(
        "cells", po::value<std::string>()->default_value("all"),
        "cells to walk: all, or a list such as \"0 45 90\"")(
        "cell_stride", po::value<int>()->default_value(1),
        "with --cells all: every N-th filled cell (a stated subset)")(
        "scenarios", po::value<std::string>()->default_value("all"),
        "scenarios to run: all, or a list of names (--list-scenarios)")(
        "list-scenarios", po::bool_switch(), "print the scenarios and exit")(
        "loop", po::value<std::string>()->default_value("both"), "open, closed or both")(
        "walk_s", po::value<double>()->default_value(10.0), "s of walking per cell")(
        "threads", po::value<int>()->default_value(2), "walks in parallel")(
        "seed", po::value<int>()->default_value(1), "seed of the sensor noise and command losses");
    if (!cfg.parse(argc, argv)) return 0;
    const std::vector<evoloco::Scenario> all = evoloco::robustness_scenarios();
    if (cfg.get<bool>("list-scenarios")) {
      for (const auto& s : all)
        std::printf("%-20s %-36s evoloco-simulator %s\n", s.name.c_str(), s.description.c_str(),
                    s.simulator_args.c_str());
      return 0;
    }
    if (!cfg.has("archive")) cfg.fail("archive", "is required (an archive.lcmbin file)");
    const fs::path archive_path = cfg.get<std::string>("archive");
    const evoloco::archive_t archive = evoloco::load_archive(archive_path);
    const evoloco::RobotModel robot = evoloco::load_robot(cfg);
    const evoloco::SimulatorParams sim_params = evoloco::simulator_params(cfg);
    const evoloco::ControllerParams ctrl_params = evoloco::controller_params(
        cfg, robot, evoloco::resolve_project_path(cfg.get_path("robot.file")).string());

    evoloco::RobustnessOptions o;
    o.walk.walk_s = cfg.get_in_range<double>("walk_s", 0.01, 3600.0);
    o.walk.physics_per_tick =
        std::max(1, static_cast<int>(std::lround(ctrl_params.dt_s / sim_params.world.dt_s)));
    o.threads = cfg.get_in_range<int>("threads", 1, 64);
    o.seed = static_cast<uint64_t>(cfg.get_in_range<int>("seed", 0, 2'000'000'000));
    const std::string loop = cfg.get<std::string>("loop");
    if (loop == "open" || loop == "both") o.closed_loop.push_back(false);
    if (loop == "closed" || loop == "both") o.closed_loop.push_back(true);
    if (o.closed_loop.empty()) cfg.fail("loop", "must be open, closed or both");
    const int stride = cfg.get_in_range<int>("cell_stride", 1, 1000);
    if (cfg.get<std::string>("cells") == "all") {
      int k = 0;
      for (int c = 0; c < archive.num_cells; ++c)
        if (archive.cells[c].filled && k++ % stride == 0) o.cells.push_back(c);
    } else {
      for (double c : cfg.get_numbers("cells")) {
        const int ci = static_cast<int>(c);
        if (ci < 0 || ci >= archive.num_cells || !archive.cells[ci].filled)
          cfg.fail("cells", "names cell " + std::to_string(ci) + ", which is not filled");
        o.cells.push_back(ci);
      }
    }
    if (o.cells.empty()) cfg.fail("cells", "selects no filled cell");
    if (cfg.get<std::string>("scenarios") == "all") {
      o.scenarios = all;
    } else {
      std::istringstream words(cfg.get<std::string>("scenarios"));
      for (std::string w; words >> w;) {
        const auto it =
            std::find_if(all.begin(), all.end(), [&](const auto& s) { return s.name == w; });
        if (it == all.end())
          cfg.fail("scenarios", "names '" + w + "', not a scenario (--list-scenarios)");
        o.scenarios.push_back(*it);
      }
      if (o.scenarios.empty()) cfg.fail("scenarios", "names no scenario");
    }
    const fs::path out_dir = cfg.get<std::string>("out");
    fs::create_directories(out_dir);
    const size_t walks = o.cells.size() * o.scenarios.size() * o.closed_loop.size();
    std::printf(
        "evoloco-robustness: archive %s (%s), %zu cells x %zu scenarios x %zu loops = %zu walks "
        "of %.1f s on %d threads\n",
        archive.archive_id.c_str(), archive.gait.c_str(), o.cells.size(), o.scenarios.size(),
        o.closed_loop.size(), walks, o.walk.walk_s, o.threads);
    std::fflush(stdout);
    const auto t0 = std::chrono::steady_clock::now();
    const auto results = evoloco::run_robustness(
        robot, sim_params, ctrl_params, archive, o, [&](int done, int total) {
          if (done % 10 == 0 || done == total) {
            const double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::fprintf(stderr, "\r  %d/%d walks, %.0f s, about %.0f s left   ", done, total, s,
                         s / done * (total - done));
            if (done == total) std::fprintf(stderr, "\n");
          }
        });
    nlohmann::json doc = evoloco::robustness_json(results, o.scenarios);
    doc["archive"] = archive_path.string();
    doc["archive_id"] = archive.archive_id;
    doc["gait"] = archive.gait;
    doc["walk_s"] = o.walk.walk_s;
    doc["seed"] = o.seed;
    doc["cell_list"] = o.cells;
    doc["closed_loop_channels"] = cfg.get<std::string>("reference.closed_loop_channels");
    doc["closed_loop_gain"] = ctrl_params.closed_loop_gain;
    const fs::path json = out_dir / "robustness.json";
    {
      std::ofstream f(json.string() + ".tmp");
      f << doc.dump(2) << "\n";
      if (!f) throw std::runtime_error("cannot write " + json.string() + ".tmp");
    }
    fs::rename(json.string() + ".tmp", json);
    std::cout << evoloco::robustness_table(results, o.scenarios);
    std::printf("evoloco-robustness: %.0f s; wrote %s (figure: scripts/plot-robustness %s)\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                json.c_str(), out_dir.c_str());
    return 0;
  });
}
