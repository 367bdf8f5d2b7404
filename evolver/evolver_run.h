#pragma once
// The MAP-Elites loop with its budget and checkpoints, on one or more ranks, pipelined: batch
// g is evaluated while generation g-1 is verified and inserted and batch g+1 is made.
//
// The rule (docs/evolver.md, "Pipeline"): batch g is made from the archive with generations
// 0 .. g-2 inserted (one generation of lag), and generation g is inserted in index order into
// the archive with 0 .. g-1 inserted. Genome i of batch g depends only on (seed, g, i, that
// archive), results are written by index, and the budget counts whole batches, so the archive
// is a function of (config, seed, evaluation budget): not of the thread count, the number of
// ranks, timing, or an interruption (checkpoint + resume).
#include <evoloco/archive_t.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "evolver/map_elites.h"
#include "evolver/ranks.h"
#include "evolver/worker_pool.h"

namespace evoloco {

struct RunCounters {
  int64_t generation = 0;       // batches evaluated
  int64_t evaluations = 0;      // episodes evaluated
  int64_t steps = 0;            // SRBD steps simulated (by the evaluator, not the verifier)
  int64_t invalid = 0;          // episodes with a non-finite state
  double wall_s = 0;            // s, evolver time (continues over resumes)
  double full_coverage_s = -1;  // s, when all cells were first filled
  int64_t full_coverage_evaluations = -1;
  int64_t verified = 0;  // would-be elites re-evaluated by the verifier (this session)
  // This session, on the root:
  std::vector<int64_t> rank_evaluations;  // episodes each rank evaluated
  double eval_s = 0;                      // s the root's evaluator was busy
  double side_s = 0;       // s of verify + insert + make-batch work on the root's main thread
  double eval_wait_s = 0;  // s the root's main thread waited for its own evaluation
  double session_s = 0;    // s of this session's run(), pauses left out
  int64_t session_batches = 0;
  int64_t session_steps = 0;  // steps of this session
  double cpu_s = 0;     // CPU s of this process (all threads) in this session's run(), pauses out
  int64_t pauses = 0;   // set_pause(): pauses taken
  double paused_s = 0;  // s spent in them (not in wall_s, session_s, cpu_s)
};

/// What a checkpoint file holds (format 2): a text header (one "key value" per line after the
/// magic line), then the cells, LCM-encoded as an archive_t, then the pipeline's pending
/// candidates (the generation evaluated but not yet inserted).
struct Checkpoint {
  uint64_t seed = 0;
  uint64_t config_hash = 0;  // FNV-1a 64 of RunOptions::config_text
  RunCounters counters;      // `verified` and the session figures are not recorded
  archive_t cells;
  std::vector<char> pending;  // encoded candidates (evolver/byte_buffer.h), read by the run
};

/// Reads a checkpoint from `in` (which must be seekable: the sizes in the header are checked
/// against the bytes that follow it before anything is allocated). Throws std::runtime_error
/// naming `source` and what is wrong: not a checkpoint, format 1, a missing, repeated, unknown
/// or bad header key, sizes that disagree with the file, or a corrupt archive (ArchiveError).
Checkpoint read_checkpoint(std::istream& in, const std::string& source);

/// An elite-to-be: genome `index` of a batch whose evaluation would improve the archive.
struct Candidate {
  int32_t index = 0;
  Evaluation eval;  // the evaluator's result
  std::vector<float> genome;
};

struct RunOptions {
  uint64_t seed = 1;
  double budget_s = 0;               // <= 0: no wall-time budget
  int64_t budget_evals = 0;          // <= 0: no evaluation budget (whole batches, may overshoot)
  std::filesystem::path checkpoint;  // "" : none (root only)
  double checkpoint_interval_s = 10;
  bool resume = false;      // continue from `checkpoint` when it exists
  std::string config_text;  // recorded; a resume with other settings is refused
};

class EvolverRun {
 public:
  /// ranks: null for one process. Every rank constructs its EvolverRun with the same settings;
  /// only the root reads the checkpoint (the others receive the state in run()).
  EvolverRun(MapElites& me, BatchEvaluator& evaluator, const RunOptions& options,
             Ranks* ranks = nullptr);

  // Optional: every evaluation that would improve its cell is evaluated again by `verifier`
  // (the double-precision reference) and that result is inserted. The fast evaluator's float
  // rounding grows chaotically over an episode, so an elite it finds can fall in the reference
  // the controller runs; with a verifier the archive holds reference results only. Each rank
  // verifies the candidates of its own share, on its main thread, while its next share is
  // evaluated.
  void set_verifier(BatchEvaluator* verifier) { verifier_ = verifier; }

  /// Optional, root only: after the batch that reaches every `every_evaluations`-th episode
  /// (counted from 0, so the same batches in a resumed run), the run queues nothing ahead, lets
  /// the evaluator go idle and calls `pause()` (the kernel probe times the same evaluator
  /// there: evolver/kernel_probe.h). The pause's wall and CPU time are left out of wall_s,
  /// session_s and cpu_s (also out of --budget-s). Changes no result: what is evaluated and
  /// inserted, and in which order, does not depend on when batches are queued.
  void set_pause(int64_t every_evaluations, std::function<void()> pause) {
    pause_every_ = every_evaluations;
    pause_ = std::move(pause);
  }

  // Called on the root after every batch with the counters and the number of cells that changed.
  using AfterBatch = std::function<void(const RunCounters&, int changed)>;
  // Runs until a budget is spent (or stop() returns true on the root); writes a final
  // checkpoint (the pipeline's state, so a resume with a larger budget continues exactly), then
  // inserts the last generation. On every rank the archive ends the same.
  RunCounters run(const AfterBatch& after_batch = {}, const std::function<bool()>& stop = {});
  const RunCounters& counters() const { return c_; }
  bool resumed() const { return resumed_; }
  /// The share of a batch of `batch` genomes that rank r of n evaluates: [first, first + count).
  static void share(int batch, int r, int n, int& first, int& count);

 private:
  void save_checkpoint() const;
  bool load_checkpoint();
  // Verifies this rank's candidates, inserts the previous generation (root), sends the change
  // to every rank; returns the number of cells changed.
  int insert_pending(Ranks& ranks);

  MapElites& me_;
  BatchEvaluator& eval_;
  BatchEvaluator* verifier_ = nullptr;
  int64_t pause_every_ = 0;
  std::function<void()> pause_;
  Ranks* ranks_;
  RunOptions opt_;
  RunCounters c_;
  bool resumed_ = false;
  std::vector<Candidate> pending_all_;   // root: candidates of the last evaluated batch
  std::vector<Candidate> pending_mine_;  // this rank's share of them
};

}  // namespace evoloco
