// evoloco-track: tracks every filled cell of an archive on the ODE full-body robot, with the
// controller and the simulator coupled in this process, and writes DIR/tracking.json,
// DIR/tracking.csv and (with scripts/plot-tracking) the figure.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "controller/controller_options.h"
#include "controller/tracking/batch_tracker.h"
#include "core/archive/archive_file.h"
#include "simulator/simulator_options.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-track", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-track",
                        "tracks every filled archive cell on the ODE robot (controller and "
                        "simulator in one process) and writes DIR/tracking.json",
                        "config/track.ini");
    evoloco::add_simulator_options(cfg.options());
    evoloco::add_controller_options(cfg.options());
    cfg.options().add_options()("archive", po::value<std::string>(),
                                "archive file (archive.lcmbin)")(
        "out", po::value<std::string>()->default_value("out/track"), "output directory")(
        "cells", po::value<std::string>()->default_value("all"),
        "cells to track: all, or a list such as \"0 45 90\"")(
        "walk_s", po::value<double>()->default_value(10.0), "s of walking per cell")(
        "threads", po::value<int>()->default_value(2), "cells tracked in parallel")(
        "trace", po::value<bool>()->default_value(false),
        "also write DIR/trace/cell_NNN.csv: reference and robot trunk at 100 Hz");
    if (!cfg.parse(argc, argv)) return 0;
    if (!cfg.has("archive")) cfg.fail("archive", "is required (an archive.lcmbin file)");
    const fs::path archive_path = cfg.get<std::string>("archive");
    const evoloco::archive_t archive = evoloco::load_archive(archive_path);
    const evoloco::RobotModel robot = evoloco::load_robot(cfg);
    const evoloco::SimulatorParams sim_params = evoloco::simulator_params(cfg);
    const evoloco::ControllerParams ctrl_params = evoloco::controller_params(
        cfg, robot, evoloco::resolve_project_path(cfg.get_path("robot.file")).string());
    evoloco::TrackOptions opt;
    opt.walk_s = cfg.get_in_range<double>("walk_s", 0.01, 3600.0);
    opt.physics_per_tick =
        std::max(1, static_cast<int>(std::lround(ctrl_params.dt_s / sim_params.world.dt_s)));
    const int threads = cfg.get_in_range<int>("threads", 1, 64);
    const bool trace = cfg.get<bool>("trace");
    if (trace)
      opt.trace_every = std::max(1, static_cast<int>(std::lround(0.01 / ctrl_params.dt_s)));

    std::vector<int> cells;
    if (cfg.get<std::string>("cells") == "all") {
      for (int c = 0; c < archive.num_cells; ++c)
        if (archive.cells[c].filled) cells.push_back(c);
    } else {
      for (double c : cfg.get_numbers("cells")) {
        const int ci = static_cast<int>(c);
        if (ci < 0 || ci >= archive.num_cells || !archive.cells[ci].filled) {
          cfg.fail("cells", "names cell " + std::to_string(ci) + ", which is not filled");
        }
        cells.push_back(ci);
      }
    }
    const fs::path out_dir = cfg.get<std::string>("out");
    fs::create_directories(out_dir);
    std::printf(
        "evoloco-track: archive %s (%s, %d filled cells), tracking %zu cells for %.1f s "
        "each on %d threads, %s loop\n",
        archive.archive_id.c_str(), archive.gait.c_str(),
        static_cast<int>(std::count_if(archive.cells.begin(), archive.cells.end(),
                                       [](const auto& c) { return c.filled; })),
        cells.size(), opt.walk_s, threads, ctrl_params.closed_loop ? "closed" : "open");
    std::fflush(stdout);

    std::vector<evoloco::CellTracking> results(cells.size());
    std::atomic<size_t> next{0};
    std::atomic<int> done{0};
    std::mutex print;
    auto worker = [&] {
      for (size_t i; (i = next++) < cells.size();) {
        results[i] = evoloco::track_cell(robot, sim_params, ctrl_params, archive, cells[i], opt);
        const int d = ++done;
        const std::lock_guard<std::mutex> lock(print);
        const auto& r = results[i];
        std::printf(
            "  [%3d/%zu] cell %3d  %s  srbd (%+.2f, %+.2f)  robot (%+.2f, %+.2f)  "
            "err %.2f  heading %.1f deg%s%s\n",
            d, cells.size(), r.cell, r.fell ? "FELL " : "ok   ", r.srbd_x, r.srbd_y, r.robot_x,
            r.robot_y, r.position_error_ratio, r.heading_error_deg, r.fault.empty() ? "" : "  ",
            r.fault.c_str());
        std::fflush(stdout);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();

    const evoloco::TrackingSummary s = evoloco::summarise(results);
    const fs::path json = out_dir / "tracking.json";
    {
      std::ofstream f(json.string() + ".tmp");
      f << "{\n  \"archive\": \"" << archive_path.string() << "\",\n  \"archive_id\": \""
        << archive.archive_id << "\",\n  \"gait\": \"" << archive.gait << "\",\n  \"loop\": \""
        << (ctrl_params.closed_loop ? "closed" : "open") << "\",\n  \"walk_s\": " << opt.walk_s
        << ",\n  \"cells\": " << s.cells << ",\n  \"tracked\": " << s.tracked
        << ",\n  \"median_position_error_ratio\": " << s.median_position_error_ratio
        << ",\n  \"median_heading_error_deg\": " << s.median_heading_error_deg
        << ",\n  \"compute_p50_us\": " << s.compute_p50_us
        << ",\n  \"compute_p99_us\": " << s.compute_p99_us << ",\n  \"per_cell\": [\n";
      for (size_t i = 0; i < results.size(); ++i) {
        const auto& r = results[i];
        f << "    {\"cell\": " << r.cell << ", \"fell\": " << (r.fell ? "true" : "false")
          << ", \"walked_s\": " << r.walked_s << ", \"srbd_x\": " << r.srbd_x
          << ", \"srbd_y\": " << r.srbd_y << ", \"robot_x\": " << r.robot_x
          << ", \"robot_y\": " << r.robot_y
          << ", \"position_error_ratio\": " << r.position_error_ratio
          << ", \"heading_error_deg\": " << r.heading_error_deg
          << ", \"mean_wbik_residual_m\": " << r.mean_wbik_residual_m
          << ", \"compute_p50_us\": " << r.compute_p50_us
          << ", \"compute_p99_us\": " << r.compute_p99_us << "}"
          << (i + 1 < results.size() ? "," : "") << "\n";
      }
      f << "  ]\n}\n";
    }
    fs::rename(json.string() + ".tmp", json);
    if (trace) {
      fs::create_directories(out_dir / "trace");
      for (const auto& r : results) {
        char name[32];
        std::snprintf(name, sizeof name, "cell_%03d.csv", r.cell);
        std::ofstream f(out_dir / "trace" / name);
        f << "t_s,ref_x,ref_y,ref_z,ref_roll,ref_pitch,ref_yaw,robot_x,robot_y,robot_z,robot_roll,"
             "robot_pitch,robot_yaw,d_t_s,d_com_x,d_com_y,d_com_z,d_vel_x,d_vel_y,d_vel_z,d_rot_x,"
             "d_rot_y,d_rot_z,d_angvel_x,d_angvel_y,d_angvel_z,d_foot_xy_max,d_foot_z_max\n";
        for (const auto& row : r.trace) {
          f << row.t_s;
          for (const auto* v : {&row.ref_pos, &row.ref_rpy, &row.robot_pos, &row.robot_rpy})
            f << ',' << (*v)[0] << ',' << (*v)[1] << ',' << (*v)[2];
          const evoloco::ResyncDifference& d = row.difference;
          f << ',' << d.t_s;
          for (const auto* v : {&d.com_pos, &d.com_vel, &d.rotation, &d.angvel})
            f << ',' << (*v)[0] << ',' << (*v)[1] << ',' << (*v)[2];
          f << ',' << d.stance_foot_xy_max << ',' << d.stance_foot_z_max << '\n';
        }
      }
      std::printf("  wrote %zu traces to %s\n", results.size(), (out_dir / "trace").c_str());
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
