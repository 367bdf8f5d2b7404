#pragma once
/// @file
/// The evolver process's own options (seed, budget, threads, evaluator, output, resume, ...) and
/// the two views of its effective configuration that the run records:
///  - search_config_text(): the settings that define the search (no run budget, output or LCM
///    keys); a resume must have the same (RunOptions::config_text);
///  - archive_config_text(): what the archive records (config_text, part of archive_id): the
///    search and its budget without the run's plumbing (threads, output folder, resume,
///    terminal, LCM, checkpoint interval, rank timeout), so the archive is a function of
///    (config, seed, budget) only: the same for any thread or rank count.
/// Both filter Config::effective_text() (a top-level key block, then `[section]` blocks).
#include <filesystem>
#include <memory>
#include <string>

#include "core/config/config.h"
#include "core/srbd/srbd_config.h"
#include "evolver/batch_evaluator.h"
#include "evolver/evolver_run.h"

namespace evoloco {

/// Adds seed, budget-s, budget-evals, threads, rank-timeout-s, evaluator, verify-elites, out,
/// resume, checkpoint-interval-s, no-lcm and quiet.
void add_evolver_run_options(po::options_description& options);

/// The run's options from the parsed configuration: seed, budgets (at least one must be set),
/// OUT/checkpoint.bin and its interval, resume, and search_config_text() of the effective text.
RunOptions evolver_run_options(const Config& cfg, const std::filesystem::path& out);

/// The evaluator the `evaluator` key names (batched or scalar) on `threads` threads, and, for
/// batched with verify-elites, the scalar reference on one thread as the verifier of would-be
/// elites (it verifies on the main thread while the evaluator's threads run the next batch:
/// evolver/evolver_run.h). world must outlive both.
struct RunEvaluators {
  std::string kind;
  std::unique_ptr<BatchEvaluator> evaluator;
  std::unique_ptr<BatchEvaluator> verifier;  ///< null: none
};
RunEvaluators make_run_evaluators(const Config& cfg, const SrbdWorld& world, int num_cells,
                                  int threads);

/// The effective text without its top-level keys and the [lcm] and [progress] sections.
std::string search_config_text(const std::string& effective_text);
/// The effective text without [lcm] and [progress] and with only the top-level keys seed,
/// budget-s, budget-evals, evaluator and verify-elites.
std::string archive_config_text(const std::string& effective_text);

}  // namespace evoloco
