#include "evolver/output_files.h"

#include <cmath>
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
  std::FILE* f = open_or_throw(path, "w");
  const auto& c = s.counters;
  std::fprintf(f, "{\n");
  std::fprintf(f, "  \"gait\": \"%s\",\n", s.gait.c_str());
  std::fprintf(f, "  \"seed\": %llu,\n", static_cast<unsigned long long>(s.seed));
  std::fprintf(f, "  \"threads\": %d,\n", s.threads);
  std::fprintf(f, "  \"evaluations\": %lld,\n", static_cast<long long>(c.evaluations));
  std::fprintf(f, "  \"invalid\": %lld,\n", static_cast<long long>(c.invalid));
  std::fprintf(f, "  \"steps\": %lld,\n", static_cast<long long>(c.steps));
  std::fprintf(f, "  \"wall_s\": %.3f,\n", c.wall_s);
  std::fprintf(f, "  \"steps_per_s\": %.1f,\n", c.wall_s > 0 ? c.steps / c.wall_s : 0.0);
  std::fprintf(f, "  \"episodes_per_s\": %.1f,\n", c.wall_s > 0 ? c.evaluations / c.wall_s : 0.0);
  // A genome evaluation is robust_episodes SRBD episodes (the ensemble of [robust]).
  std::fprintf(f, "  \"robust_episodes\": %d,\n", s.robust_episodes);
  std::fprintf(f, "  \"genome_evals_per_s\": %.1f,\n",
               c.wall_s > 0 ? c.evaluations / c.wall_s : 0.0);
  std::fprintf(f, "  \"coverage\": %d,\n", s.coverage);
  std::fprintf(f, "  \"num_cells\": %d,\n", s.num_cells);
  std::fprintf(f, "  \"qd_score\": %.6f,\n", s.qd_score);
  std::fprintf(f, "  \"best_fitness\": %.6f,\n", s.best_fitness);
  std::fprintf(f, "  \"best_distance\": %.6f,\n", s.best_distance);
  std::fprintf(f, "  \"median_distance\": %.6f,\n", s.median_distance);
  std::fprintf(f, "  \"cells_over_1m\": %d,\n", s.cells_over_1m);
  std::fprintf(f, "  \"full_coverage_s\": %.3f,\n", c.full_coverage_s);
  std::fprintf(f, "  \"full_coverage_evaluations\": %lld,\n",
               static_cast<long long>(c.full_coverage_evaluations));
  std::fprintf(f, "  \"generations\": %lld,\n", static_cast<long long>(c.generation));
  std::fprintf(f, "  \"resumed\": %s,\n", s.resumed ? "true" : "false");
  std::fprintf(f, "  \"archive_id\": \"%s\"\n", s.archive_id.c_str());
  std::fprintf(f, "}\n");
  std::fclose(f);
}

}  // namespace evoloco
