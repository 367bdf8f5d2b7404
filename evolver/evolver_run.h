#pragma once
// The MAP-Elites loop with its budget and checkpoints: make a batch, evaluate it, insert it,
// report. A run is fixed by its seed: the batch of generation g depends only on (seed, g, the
// archive), and evaluation results are written by index, so the thread count and an
// interruption (checkpoint + resume) do not change the archive.
#include <evoloco/archive_t.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <istream>
#include <memory>
#include <string>

#include "evolver/map_elites.h"
#include "evolver/worker_pool.h"

namespace evoloco {

struct RunCounters {
  int64_t generation = 0;       // batches done
  int64_t evaluations = 0;      // episodes evaluated
  int64_t steps = 0;            // SRBD steps simulated
  int64_t invalid = 0;          // episodes with a non-finite state
  double wall_s = 0;            // s, evolver time (continues over resumes)
  double full_coverage_s = -1;  // s, when all cells were first filled
  int64_t full_coverage_evaluations = -1;
  int64_t verified = 0;  // would-be elites re-evaluated by the verifier (this process only)
};

/// What a checkpoint file holds: a text header (one "key value" per line after the magic line)
/// and then the cells, LCM-encoded as an archive_t of nominal network shape (P - 3)-1-1.
struct Checkpoint {
  uint64_t seed = 0;
  uint64_t config_hash = 0;  // FNV-1a 64 of RunOptions::config_text
  RunCounters counters;      // `verified` is not recorded (it counts this process only)
  archive_t cells;
};

/// Reads a checkpoint from `in` (which must be seekable: the archive's size is checked against
/// the bytes that follow the header). Throws std::runtime_error naming `source` and what is
/// wrong: not a checkpoint, a missing, repeated, unknown or bad header key, an archive_bytes
/// that disagrees with the file, or a corrupt archive (ArchiveError).
Checkpoint read_checkpoint(std::istream& in, const std::string& source);

struct RunOptions {
  uint64_t seed = 1;
  double budget_s = 0;               // <= 0: no wall-time budget
  int64_t budget_evals = 0;          // <= 0: no evaluation budget (whole batches, may overshoot)
  std::filesystem::path checkpoint;  // "" : none
  double checkpoint_interval_s = 10;
  bool resume = false;      // continue from `checkpoint` when it exists
  std::string config_text;  // recorded; a resume with other settings is refused
  int threads = 1;          // for making the batches (the evaluators have their own)
};

class EvolverRun {
 public:
  EvolverRun(MapElites& me, BatchEvaluator& evaluator, const RunOptions& options);

  // Optional: every evaluation that would improve its cell is evaluated again by `verifier`
  // (the double-precision reference) and that result is inserted. The fast evaluator's float
  // rounding grows chaotically over an episode, so an elite it finds can fall in the reference
  // the controller runs; with a verifier the archive holds reference results only.
  void set_verifier(BatchEvaluator* verifier) { verifier_ = verifier; }

  // Called after every batch with the counters and the number of cells that changed.
  using AfterBatch = std::function<void(const RunCounters&, int changed)>;
  // Runs until a budget is spent (or stop() returns true); writes a final checkpoint.
  RunCounters run(const AfterBatch& after_batch = {}, const std::function<bool()>& stop = {});
  const RunCounters& counters() const { return c_; }
  bool resumed() const { return resumed_; }

 private:
  void save_checkpoint() const;
  bool load_checkpoint();

  MapElites& me_;
  BatchEvaluator& eval_;
  BatchEvaluator* verifier_ = nullptr;
  std::unique_ptr<WorkerPool> batch_pool_;  // opt_.threads - 1 workers for make_batch
  RunOptions opt_;
  RunCounters c_;
  bool resumed_ = false;
};

}  // namespace evoloco
