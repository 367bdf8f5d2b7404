#include "evolver/output_files.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace evoloco {

namespace {
std::FILE* open_or_throw(const std::filesystem::path& p, const char* mode) {
  std::FILE* f = std::fopen(p.c_str(), mode);
  if (!f) throw std::runtime_error("evolver: cannot write '" + p.string() + "'");
  return f;
}
}  // namespace

void write_cells_csv(const std::filesystem::path& path, const MapElites& me) {
  std::FILE* f = open_or_throw(path, "w");
  std::fprintf(f, "cell,filled,fitness,heading_rad,final_x,final_y,final_yaw,distance\n");
  for (int i = 0; i < me.settings().num_cells; ++i) {
    const Elite& e = me.cells()[i];
    std::fprintf(f, "%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", i, e.filled ? 1 : 0, e.fitness,
                 e.heading, e.final_x, e.final_y, e.final_yaw, std::hypot(e.final_x, e.final_y));
  }
  std::fclose(f);
}

ProgressCsv::ProgressCsv(const std::filesystem::path& path, bool append) {
  const bool header = !append || !std::filesystem::exists(path);
  f_ = open_or_throw(path, append ? "a" : "w");
  if (header) {
    std::fprintf(f_,
                 "elapsed_s,evaluations,steps,invalid,steps_per_s,coverage,qd_score,best_fitness,"
                 "best_distance,median_distance\n");
  }
}

ProgressCsv::~ProgressCsv() {
  if (f_) std::fclose(f_);
}

void ProgressCsv::add(const ProgressRow& r) {
  std::fprintf(f_, "%.3f,%lld,%lld,%lld,%.6g,%d,%.6f,%.6f,%.6f,%.6f\n", r.elapsed_s,
               static_cast<long long>(r.evaluations), static_cast<long long>(r.steps),
               static_cast<long long>(r.invalid), r.steps_per_s, r.coverage, r.qd_score,
               r.best_fitness, r.best_distance, r.median_distance);
  std::fflush(f_);
}

void write_summary_json(const std::filesystem::path& path, const Summary& s) {
  const auto& c = s.counters;
  nlohmann::ordered_json j;
  j["gait"] = s.gait;
  j["seed"] = s.seed;
  j["ranks"] = s.ranks;
  j["threads"] = s.threads;
  j["evaluations"] = c.evaluations;
  j["rank_evaluations"] = c.rank_evaluations;
  j["invalid"] = c.invalid;
  j["steps"] = c.steps;
  j["wall_s"] = c.wall_s;
  j["steps_per_s"] = c.wall_s > 0 ? c.steps / c.wall_s : 0.0;
  j["episodes_per_s"] = c.wall_s > 0 ? c.evaluations / c.wall_s : 0.0;
  // A genome evaluation is robust_episodes SRBD episodes (the ensemble of [robust]).
  j["robust_episodes"] = s.robust_episodes;
  j["genome_evals_per_s"] = c.wall_s > 0 ? c.evaluations / c.wall_s : 0.0;
  j["coverage"] = s.coverage;
  j["num_cells"] = s.num_cells;
  j["qd_score"] = s.qd_score;
  j["best_fitness"] = s.best_fitness;
  j["best_distance"] = s.best_distance;
  j["median_distance"] = s.median_distance;
  j["cells_over_1m"] = s.cells_over_1m;
  j["full_coverage_s"] = c.full_coverage_s;
  j["full_coverage_evaluations"] = c.full_coverage_evaluations;
  j["generations"] = c.generation;
  j["verified"] = c.verified;
  j["resumed"] = s.resumed;
  // This session (since the start or the resume), measured on the root.
  const double batches = static_cast<double>(std::max<int64_t>(1, c.session_batches));
  j["session"] = {{"wall_s", c.session_s},
                  {"batches", c.session_batches},
                  {"eval_s", c.eval_s},
                  {"side_s", c.side_s},
                  {"eval_wait_s", c.eval_wait_s},
                  {"comm_wait_s", s.comm.wait_s},
                  {"bytes_sent", s.comm.bytes_sent},
                  {"bytes_received", s.comm.bytes_received},
                  {"messages", s.comm.messages},
                  {"bytes_per_batch", (s.comm.bytes_sent + s.comm.bytes_received) / batches},
                  {"comm_wait_s_per_batch", s.comm.wait_s / batches},
                  {"eval_s_per_batch", c.eval_s / batches},
                  {"cpu_s", c.cpu_s},
                  {"steps_per_cpu_s", c.cpu_s > 0 ? c.session_steps / c.cpu_s : 0.0},
                  {"pauses", c.pauses},
                  {"paused_s", c.paused_s}};
  // The kernel timed in this process, interleaved with the run (--bench-kernel).
  if (!s.kernel.is_null()) {
    j["kernel_steps_per_s"] = s.kernel["steps_per_s"];
    j["kernel_share"] = s.kernel["share_wall"];
    j["kernel_share_cpu"] = s.kernel["share_cpu"];
    j["kernel"] = s.kernel;
  }
  j["archive_id"] = s.archive_id;
  std::ofstream out(path);
  if (!out) throw std::runtime_error("evolver: cannot write '" + path.string() + "'");
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error("evolver: writing '" + path.string() + "' failed");
}

}  // namespace evoloco
