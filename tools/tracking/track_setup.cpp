#include "tools/tracking/track_setup.h"

#include <atomic>
#include <cmath>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "controller/controller_options.h"
#include "core/archive/archive_file.h"
#include "simulator/simulator_options.h"

namespace evoloco {

void add_track_options(po::options_description& options, const std::string& default_out,
                       const std::string& threads_help) {
  add_simulator_options(options);
  add_controller_options(options);
  options.add_options()("archive", po::value<std::string>(), "archive file (archive.lcmbin)")(
      "out", po::value<std::string>()->default_value(default_out), "output directory")(
      "cells", po::value<std::string>()->default_value("all"),
      "cells to track: all, or a list such as \"0 45 90\"")(
      "walk_s", po::value<double>()->default_value(10.0), "s of walking per cell")(
      "threads", po::value<int>()->default_value(2), threads_help.c_str());
}

TrackSetup track_setup(const Config& cfg) {
  if (!cfg.has("archive")) cfg.fail("archive", "is required (an archive.lcmbin file)");
  const std::filesystem::path archive_path = cfg.get<std::string>("archive");
  RobotModel robot = load_robot(cfg);
  const ControllerParams ctrl =
      controller_params(cfg, robot, resolve_project_path(cfg.get_path("robot.file")).string());
  TrackSetup s{archive_path, load_archive(archive_path), std::move(robot), simulator_params(cfg),
               ctrl,         cfg.get<std::string>("out")};
  s.walk_s = cfg.get_in_range<double>("walk_s", 0.01, 3600.0);
  s.physics_per_tick =
      std::max(1, static_cast<int>(std::lround(s.ctrl_params.dt_s / s.sim_params.world.dt_s)));
  s.threads = cfg.get_in_range<int>("threads", 1, 64);
  std::filesystem::create_directories(s.out_dir);
  return s;
}

std::vector<int> select_cells(const Config& cfg, const archive_t& archive, int stride) {
  std::vector<int> cells;
  if (cfg.get<std::string>("cells") == "all") {
    int k = 0;
    for (int c = 0; c < archive.num_cells; ++c)
      if (archive.cells[c].filled && k++ % stride == 0) cells.push_back(c);
    return cells;
  }
  for (double c : cfg.get_numbers("cells")) {
    const int ci = static_cast<int>(c);
    if (ci < 0 || ci >= archive.num_cells || !archive.cells[ci].filled) {
      cfg.fail("cells", "names cell " + std::to_string(ci) + ", which is not filled");
    }
    cells.push_back(ci);
  }
  return cells;
}

std::vector<CellTracking> track_cells(
    const TrackSetup& setup, const std::vector<int>& cells, const TrackOptions& options,
    const std::function<void(int done, const CellTracking& result)>& on_done) {
  std::vector<CellTracking> results(cells.size());
  std::atomic<size_t> next{0};
  int done = 0;
  std::mutex report;
  auto worker = [&] {
    for (size_t i; (i = next++) < cells.size();) {
      results[i] = track_cell(setup.robot, setup.sim_params, setup.ctrl_params, setup.archive,
                              cells[i], options);
      const std::lock_guard<std::mutex> lock(report);
      if (on_done) on_done(++done, results[i]);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < setup.threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return results;
}

namespace {

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << text << "\n";
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

void write_json_file(const std::filesystem::path& path, const nlohmann::ordered_json& doc) {
  write_text_file(path, doc.dump(2));
}

void write_json_file(const std::filesystem::path& path, const nlohmann::json& doc) {
  write_text_file(path, doc.dump(2));
}

}  // namespace evoloco
