#pragma once
/// @file
/// What the evolver process reports while a run goes and when it ends, on the root rank:
/// EVOLOCO_PROGRESS (every 250 ms) and EVOLOCO_ARCHIVE (at most every second, when a cell
/// changed) through a ProgressPublisher, a progress.csv row and a terminal line every second,
/// the rates (steps and episodes per second over windows of at least 0.5 s of run time), and
/// at the end archive.lcmbin, cells.csv, summary.json and the closing lines.
///
///   EvolverReporter reporter(me, run_options, info, out, run.resumed(), std::move(publisher),
///                            quiet);
///   const RunCounters c = run.run([&](const RunCounters& c, int changed) {
///     reporter.on_batch(c, changed); }, stop);
///   reporter.finish(c, summary);
#include <chrono>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>

#include "core/srbd/srbd_config.h"
#include "evolver/evolver_run.h"
#include "evolver/map_elites.h"
#include "evolver/output_files.h"
#include "evolver/progress_publisher.h"

namespace evoloco {

/// The archive's description for this world and run: robot, gait, policy shape, seed, and
/// `config_text` (archive_config_text() of the effective configuration).
ArchiveInfo archive_info(const SrbdWorld& world, const std::string& gait, uint64_t seed,
                         std::string config_text);

/// What the run is, for the first line on the terminal.
struct RunBanner {
  std::string gait;
  int num_feet = 0;
  PolicyShape shape;
  int num_cells = 0, batch = 0;
  uint64_t seed = 0;
  int ranks = 1, threads = 1;
  std::string evaluator;
  bool resumed = false;
};
/// "evoloco-evolver: gait trot, 4 feet, policy 26-5-12 (207 parameters), ..." on stdout.
void print_run_banner(const RunBanner& b);

/// "evoloco-evolver: rank R of N: error: ...", then that every rank ends and the checkpoint
/// is intact, on stderr.
void print_rank_failure(int rank, int ranks, const std::exception& e,
                        const std::filesystem::path& checkpoint);

class EvolverReporter {
 public:
  /// info: the archive's description (evaluations, steps and wall time are filled in per
  /// snapshot). publisher: null for no LCM. resumed: progress.csv keeps its rows.
  EvolverReporter(const MapElites& me, const RunOptions& options, ArchiveInfo info,
                  std::filesystem::path out, const RunCounters& start, bool resumed,
                  std::unique_ptr<ProgressPublisher> publisher, bool quiet);

  /// The run's report callback: after every batch, with the cells that changed.
  void on_batch(const RunCounters& counters, int changed);

  /// Writes the last progress row, archive.lcmbin, cells.csv and summary.json (`summary`
  /// holds the run's settings; the figures are filled in here), publishes the final progress
  /// and archive, and prints the closing lines. Returns the archive's id.
  std::string finish(const RunCounters& counters, Summary summary);

 private:
  evolver_progress_t progress_message(const RunCounters& c);
  std::shared_ptr<const archive_t> snapshot(const RunCounters& c);
  void print_line(const RunCounters& c) const;

  using Clock = std::chrono::steady_clock;
  const MapElites& me_;
  RunOptions options_;
  ArchiveInfo info_;
  std::filesystem::path out_;
  std::unique_ptr<ProgressPublisher> publisher_;
  ProgressCsv progress_csv_;
  bool quiet_;
  Clock::time_point last_progress_, last_row_, last_archive_;
  double rate_t_ = 0;
  int64_t rate_steps_ = 0, rate_evals_ = 0;
  double steps_per_s_ = 0, episodes_per_s_ = 0;
  bool archive_dirty_ = true;
  int64_t seq_ = 0, archive_seq_ = 0;
};

}  // namespace evoloco
