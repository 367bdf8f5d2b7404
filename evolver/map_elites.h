#pragma once
// MAP-Elites over flat parameter vectors with a 1-D grid of heading cells.
//
// Per generation g a batch of `batch` genomes is made, genome i from its own random stream
// Rng::stream(seed, g, i) and the archive it is made from (the evolver makes batch g from the
// archive before generation g-1 is inserted: evolver/evolver_run.h): while fewer than
// random_fraction * num_cells cells are filled, each is uniform in [init_lo, init_hi]; afterwards
// Iso+LineDD of two parents x, y drawn uniformly among filled cells: x + sigma_iso N(0, I) +
// sigma_line N(0, 1) (y - x), clamped to [lo, hi]. The batch is inserted in index order; a genome
// replaces a cell's elite only when strictly better, so of two offspring landing in one cell the
// better one wins (the first on a tie).
#include <evoloco/archive_t.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "evolver/batch_evaluator.h"

namespace evoloco {

struct MapElitesSettings {
  int num_cells = 180;
  int batch = 256;
  double sigma_iso = 0.01;
  double sigma_line = 0.2;
  float lo = -1.0f, hi = 1.0f;            // parameter bounds
  float init_lo = -0.1f, init_hi = 0.1f;  // random solutions
  double random_fraction = 0.1;           // random infill until this share of cells is filled
  double fitness_offset = -10.0;          // QD score = sum over elites of max(0, f - offset)
};

struct Elite {
  bool filled = false;
  double fitness = 0;
  double heading = 0;    // rad
  double final_x = 0;    // m
  double final_y = 0;    // m
  double final_yaw = 0;  // rad
  std::vector<float> params;
};

class WorkerPool;  // evolver/worker_pool.h

class MapElites {
 public:
  MapElites(const MapElitesSettings& settings, int num_params);

  const MapElitesSettings& settings() const { return s_; }
  int num_params() const { return num_params_; }
  const std::vector<Elite>& cells() const { return cells_; }
  std::vector<Elite>& mutable_cells() { return cells_; }

  // Fills genomes (batch x num_params) for generation g; depends only on (seed, g, archive).
  // pool (may be null): the genomes are made on its threads too; each genome has its own
  // random stream, so the batch does not depend on it.
  void make_batch(uint64_t seed, int64_t generation, std::vector<float>& genomes,
                  WorkerPool* pool = nullptr) const;
  /// Genomes first .. first + count - 1 of generation g's batch (count x num_params values):
  /// the same numbers as those rows of make_batch, so ranks can each make their share.
  void make_genomes(uint64_t seed, int64_t generation, int first, int count,
                    std::vector<float>& genomes, WorkerPool* pool = nullptr) const;
  // True when insert() would put this evaluation into the archive as it is now: valid, finite,
  // in range, and its cell empty or strictly worse.
  bool improves(const Evaluation& e) const;
  // Inserts in index order; returns how many cells changed. Invalid evaluations are skipped.
  // changed_cells (may be null): the cells that changed, each once, in ascending order.
  int insert(std::span<const float> genomes, std::span<const Evaluation> evals,
             std::vector<int>* changed_cells = nullptr);

  int coverage() const;
  double qd_score() const;
  double best_fitness() const;     // -inf when empty
  double best_distance() const;    // m, largest |final (x, y)| over elites
  double median_distance() const;  // m, over filled cells; 0 when empty

 private:
  MapElitesSettings s_;
  int num_params_;
  std::vector<Elite> cells_;
};

// The archive message of the current state (archive_id set).
struct ArchiveInfo {
  std::string robot, gait, activation = "tanh";
  int num_inputs = 0, num_hidden = 0, num_outputs = 0;
  int64_t seed = 0, evaluations = 0, steps = 0;
  double wall_s = 0;
  std::string config_text;
};
archive_t to_archive(const MapElites& me, const ArchiveInfo& info, int64_t utime, int64_t seq);
// Restores cells from an archive (shape must match).
void from_archive(MapElites& me, const archive_t& archive);

}  // namespace evoloco
