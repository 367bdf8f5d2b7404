#pragma once
// The evolver's output folder: cells.csv (one row per cell), progress.csv (one row per report),
// summary.json (the run's figures). archive.lcmbin and the checkpoint are written elsewhere
// (core/archive, evolver_run).
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "evolver/evolver_run.h"

namespace evoloco {

void write_cells_csv(const std::filesystem::path& path, const MapElites& me);

struct ProgressRow {
  double elapsed_s = 0;
  int64_t evaluations = 0, steps = 0, invalid = 0;
  double steps_per_s = 0;
  int coverage = 0;
  double qd_score = 0, best_fitness = 0, best_distance = 0, median_distance = 0;
};

class ProgressCsv {
 public:
  /// append: keep existing rows (a resumed run).
  ProgressCsv(const std::filesystem::path& path, bool append);
  ~ProgressCsv();
  ProgressCsv(const ProgressCsv&) = delete;
  ProgressCsv& operator=(const ProgressCsv&) = delete;
  void add(const ProgressRow& row);

 private:
  std::FILE* f_ = nullptr;
};

struct Summary {
  std::string gait;
  uint64_t seed = 0;
  int threads = 1;  ///< per rank
  int ranks = 1;
  CommStats comm;  ///< the root's
  RunCounters counters;
  int coverage = 0, num_cells = 0;
  double qd_score = 0, best_fitness = 0, best_distance = 0, median_distance = 0;
  int cells_over_1m = 0;    ///< elites that ended at least 1 m from the start
  int robust_episodes = 1;  ///< K, SRBD episodes per genome evaluation ([robust])
  std::string archive_id;
  bool resumed = false;
  nlohmann::ordered_json kernel;  ///< --bench-kernel: KernelProbe::json(); null: not measured
};
void write_summary_json(const std::filesystem::path& path, const Summary& s);

}  // namespace evoloco
