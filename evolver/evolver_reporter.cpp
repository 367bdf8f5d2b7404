#include "evolver/evolver_reporter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/archive/archive_file.h"
#include "core/transport/lcm_bus.h"

namespace evoloco {

namespace {

// Report periods (wall clock) and the rate window (run time).
constexpr auto kProgressPeriod = std::chrono::milliseconds(250);
constexpr auto kArchivePeriod = std::chrono::seconds(1);
constexpr auto kRowPeriod = std::chrono::seconds(1);
constexpr double kRateWindowS = 0.5;

}  // namespace

ArchiveInfo archive_info(const SrbdWorld& world, const std::string& gait, uint64_t seed,
                         std::string config_text) {
  const PolicyShape shape = world.runner().shape();
  ArchiveInfo info;
  info.robot = world.robot_name();
  info.gait = gait;
  info.num_inputs = shape.num_inputs;
  info.num_hidden = shape.num_hidden;
  info.num_outputs = shape.num_outputs;
  info.seed = static_cast<int64_t>(seed);
  info.config_text = std::move(config_text);
  return info;
}

void print_run_banner(const RunBanner& b) {
  std::printf(
      "evoloco-evolver: gait %s, %d feet, policy %d-%d-%d (%d parameters), %d cells, "
      "batch %d, seed %llu, %d rank%s x %d threads, %s evaluator%s\n",
      b.gait.c_str(), b.num_feet, b.shape.num_inputs, b.shape.num_hidden, b.shape.num_outputs,
      b.shape.num_params(), b.num_cells, b.batch, static_cast<unsigned long long>(b.seed), b.ranks,
      b.ranks > 1 ? "s" : "", b.threads, b.evaluator.c_str(),
      b.resumed ? ", resumed from checkpoint" : "");
  std::fflush(stdout);
}

void print_rank_failure(int rank, int ranks, const std::exception& e,
                        const std::filesystem::path& checkpoint) {
  std::fprintf(stderr,
               "evoloco-evolver: rank %d of %d: error: %s\n  ending every rank; the last "
               "checkpoint (%s) is intact: continue with --resume\n",
               rank, ranks, e.what(), checkpoint.c_str());
  std::fflush(stderr);
}

EvolverReporter::EvolverReporter(const MapElites& me, const RunOptions& options, ArchiveInfo info,
                                 std::filesystem::path out, const RunCounters& start, bool resumed,
                                 std::unique_ptr<ProgressPublisher> publisher, bool quiet)
    : me_(me),
      options_(options),
      info_(std::move(info)),
      out_(std::move(out)),
      publisher_(std::move(publisher)),
      progress_csv_(out_ / "progress.csv", resumed),
      quiet_(quiet),
      last_progress_(Clock::now() - std::chrono::hours(1)),
      last_row_(last_progress_),
      last_archive_(last_progress_),
      rate_t_(start.wall_s),
      rate_steps_(start.steps),
      rate_evals_(start.evaluations) {}

evolver_progress_t EvolverReporter::progress_message(const RunCounters& c) {
  evolver_progress_t p{};
  p.utime = wall_utime();
  p.seq = seq_++;
  p.gait = info_.gait;
  p.evaluations = c.evaluations;
  p.steps = c.steps;
  p.invalid = c.invalid;
  p.elapsed_s = c.wall_s;
  p.time_left_s = options_.budget_s > 0 ? std::max(0.0, options_.budget_s - c.wall_s) : -1;
  p.steps_per_s = steps_per_s_;
  p.episodes_per_s = episodes_per_s_;
  p.coverage = me_.coverage();
  p.num_cells = me_.settings().num_cells;
  p.qd_score = me_.qd_score();
  p.best_fitness = me_.coverage() ? me_.best_fitness() : 0;
  p.best_distance_m = me_.best_distance();
  return p;
}

std::shared_ptr<const archive_t> EvolverReporter::snapshot(const RunCounters& c) {
  info_.evaluations = c.evaluations;
  info_.steps = c.steps;
  info_.wall_s = c.wall_s;
  return std::make_shared<const archive_t>(to_archive(me_, info_, wall_utime(), archive_seq_++));
}

void EvolverReporter::print_line(const RunCounters& c) const {
  const std::string left =
      options_.budget_s > 0
          ? std::to_string(static_cast<int>(std::max(0.0, options_.budget_s - c.wall_s))) + " s"
          : std::to_string(std::max<int64_t>(0, options_.budget_evals - c.evaluations)) + " evals";
  std::printf(
      "[%6.1f s] evals %9lld  steps/s %7.2fM  cover %3d/%d  QD %9.1f  "
      "best %5.2f m  median %5.2f m  invalid %4.1f%%  left %s\n",
      c.wall_s, static_cast<long long>(c.evaluations), steps_per_s_ / 1e6, me_.coverage(),
      me_.settings().num_cells, me_.qd_score(), me_.best_distance(), me_.median_distance(),
      100.0 * c.invalid / std::max<int64_t>(1, c.evaluations), left.c_str());
  std::fflush(stdout);
}

void EvolverReporter::on_batch(const RunCounters& c, int changed) {
  archive_dirty_ |= changed > 0;
  const auto now = Clock::now();
  if (c.wall_s - rate_t_ >= kRateWindowS) {
    steps_per_s_ = (c.steps - rate_steps_) / (c.wall_s - rate_t_);
    episodes_per_s_ = (c.evaluations - rate_evals_) / (c.wall_s - rate_t_);
    rate_t_ = c.wall_s;
    rate_steps_ = c.steps;
    rate_evals_ = c.evaluations;
  }
  if (publisher_ && now - last_progress_ >= kProgressPeriod) {
    publisher_->set_progress(progress_message(c));
    last_progress_ = now;
  }
  if (publisher_ && archive_dirty_ && now - last_archive_ >= kArchivePeriod) {
    publisher_->set_archive(snapshot(c));
    archive_dirty_ = false;
    last_archive_ = now;
  }
  if (now - last_row_ >= kRowPeriod) {
    last_row_ = now;
    progress_csv_.add({c.wall_s, c.evaluations, c.steps, c.invalid, steps_per_s_, me_.coverage(),
                       me_.qd_score(), me_.coverage() ? me_.best_fitness() : 0, me_.best_distance(),
                       me_.median_distance()});
    if (!quiet_) print_line(c);
  }
}

std::string EvolverReporter::finish(const RunCounters& c, Summary s) {
  progress_csv_.add({c.wall_s, c.evaluations, c.steps, c.invalid,
                     c.wall_s > 0 ? c.steps / c.wall_s : 0, me_.coverage(), me_.qd_score(),
                     me_.coverage() ? me_.best_fitness() : 0, me_.best_distance(),
                     me_.median_distance()});
  const auto archive = snapshot(c);
  save_archive(out_ / "archive.lcmbin", *archive);
  write_cells_csv(out_ / "cells.csv", me_);
  s.counters = c;
  s.coverage = me_.coverage();
  s.num_cells = me_.settings().num_cells;
  s.qd_score = me_.qd_score();
  s.best_fitness = me_.coverage() ? me_.best_fitness() : 0;
  s.best_distance = me_.best_distance();
  s.median_distance = me_.median_distance();
  s.cells_over_1m = 0;
  for (const auto& e : me_.cells()) {
    s.cells_over_1m += e.filled && std::hypot(e.final_x, e.final_y) >= 1.0 ? 1 : 0;
  }
  s.archive_id = archive->archive_id;
  write_summary_json(out_ / "summary.json", s);
  if (publisher_) {
    publisher_->set_progress(progress_message(c));
    publisher_->set_archive(archive);
    publisher_->finish();
  }
  std::printf(
      "evoloco-evolver: %lld episodes (%lld invalid), %.3g steps in %.1f s = %.3g "
      "steps/s; coverage %d/%d, QD %.1f, best %.2f m, median %.2f m; full coverage "
      "at %.1f s; %lld would-be elites verified by the reference\n  wrote "
      "%s/{archive.lcmbin,cells.csv,progress.csv,summary.json,checkpoint.bin} (archive %s)\n",
      static_cast<long long>(c.evaluations), static_cast<long long>(c.invalid),
      static_cast<double>(c.steps), c.wall_s, c.wall_s > 0 ? c.steps / c.wall_s : 0.0,
      me_.coverage(), me_.settings().num_cells, me_.qd_score(), me_.best_distance(),
      me_.median_distance(), c.full_coverage_s, static_cast<long long>(c.verified), out_.c_str(),
      archive->archive_id.c_str());
  return archive->archive_id;
}

}  // namespace evoloco
