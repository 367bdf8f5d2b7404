// evoloco-evolver: MAP-Elites over SRBD locomotion policies. Writes the archive (LCM-encoded
// archive_t), cells.csv, progress.csv, summary.json and a checkpoint into --out, and publishes
// EVOLOCO_PROGRESS and EVOLOCO_ARCHIVE over LCM. Under mpirun (builds with MPI) the ranks share
// every batch; rank 0 owns the archive and writes every output (docs/cluster.md).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>

#include "core/archive/archive_file.h"
#include "core/config/config.h"
#include "core/srbd/srbd_config.h"
#include "core/transport/lcm_bus.h"
#include "evolver/evolver_run.h"
#include "evolver/make_evaluator.h"
#include "evolver/map_elites_options.h"
#include "evolver/output_files.h"
#include "evolver/progress_publisher.h"
#include "evolver/ranks.h"
#ifdef EVOLOCO_HAVE_MPI
#include "evolver/mpi_ranks.h"
#endif

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop = true;
}

// The settings that define the search (no run budget, output or LCM keys): a resume must
// have the same.
std::string search_text(const std::string& effective) {
  std::istringstream in(effective);
  std::ostringstream out;
  std::string line, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') section = line;
    if (section.empty() || section == "[lcm]" || section == "[progress]") continue;
    out << line << "\n";
  }
  return out.str();
}

// The settings the archive records (config_text, part of archive_id): the search and its budget,
// without the run's plumbing (threads, output folder, resume, terminal, LCM, checkpoint
// interval, rank timeout), so the archive is a function of (config, seed, budget) only: the
// same for any thread or rank count.
std::string archive_text(const std::string& effective) {
  static const char* kept[] = {"seed", "budget-s", "budget-evals", "evaluator", "verify-elites"};
  std::istringstream in(effective);
  std::ostringstream out;
  std::string line, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') section = line;
    if (section == "[lcm]" || section == "[progress]") continue;
    if (section.empty()) {
      const std::string key = line.substr(0, line.find(" = "));
      if (std::find(std::begin(kept), std::end(kept), key) == std::end(kept)) continue;
    }
    out << line << "\n";
  }
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
#ifdef EVOLOCO_HAVE_MPI
  std::optional<evoloco::MpiSession> mpi;
  if (evoloco::MpiSession::launched_by_mpi()) mpi.emplace(&argc, &argv);
#endif
  return evoloco::run_main("evoloco-evolver", [&] {
    using namespace evoloco;
    namespace fs = std::filesystem;
    Config cfg("evoloco-evolver",
               "Evolves an archive of SRBD locomotion policies (MAP-Elites over headings).",
               "config/evolver/trot.ini");
    cfg.options().add_options()("seed", po::value<uint64_t>()->default_value(1),
                                "random seed; fixes the run")(
        "budget-s", po::value<double>()->default_value(60), "s of wall time (0: none)")(
        "budget-evals", po::value<int64_t>()->default_value(0), "episodes (0: none)")(
        "threads", po::value<int>()->default_value(2), "evaluation threads (per rank)")(
        "rank-timeout-s", po::value<double>()->default_value(60),
        "under mpirun: a rank that sends nothing for this long ends the run (it died or hangs)")(
        "evaluator", po::value<std::string>()->default_value("batched"),
        "batched (SIMD lanes, the default) or scalar (the reference)")(
        "verify-elites", po::value<bool>()->default_value(true),
        "batched: re-evaluate every would-be elite with the scalar reference before it enters "
        "the archive (the archive then holds what the controller's double-precision SRBD does)")(
        "out", po::value<std::string>()->default_value("out/evolver"), "output folder")(
        "resume", po::value<bool>()->default_value(false)->implicit_value(true),
        "continue from OUT/checkpoint.bin when it exists")(
        "checkpoint-interval-s", po::value<double>()->default_value(10), "s between checkpoints")(
        "no-lcm", po::value<bool>()->default_value(false)->implicit_value(true),
        "do not publish over LCM")("quiet",
                                   po::value<bool>()->default_value(false)->implicit_value(true),
                                   "no progress line on the terminal");
    add_map_elites_options(cfg.options());
    add_srbd_options(cfg.options());
    add_bus_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;
    const double rank_timeout_s = cfg.get_in_range<double>("rank-timeout-s", 0.1, 1e6);
    std::unique_ptr<Ranks> ranks = std::make_unique<LocalRanks>();
#ifdef EVOLOCO_HAVE_MPI
    if (mpi) ranks = std::make_unique<MpiRanks>(rank_timeout_s);
#endif
    const bool root = ranks->is_root();

    const SrbdSetup setup = srbd_setup(cfg);
    const SrbdWorld world(setup);
    const MapElitesSettings mes = map_elites_settings(cfg);

    const int threads = cfg.get_in_range<int>("threads", 1, 1024);
    const fs::path out = cfg.get<std::string>("out");
    if (root) fs::create_directories(out);
    const std::string config_text = cfg.effective_text();

    const PolicyShape shape = world.runner().shape();
    MapElites me(mes, shape.num_params());
    const std::string evaluator_kind = cfg.get<std::string>("evaluator");
    if (evaluator_kind != "batched" && evaluator_kind != "scalar") {
      cfg.fail("evaluator", "must be batched or scalar");
    }
    const auto evaluator_ptr = make_evaluator(evaluator_kind, world, mes.num_cells, threads);
    BatchEvaluator& evaluator = *evaluator_ptr;
    RunOptions ro;
    ro.seed = cfg.get<uint64_t>("seed");
    ro.budget_s = cfg.get_in_range<double>("budget-s", 0.0, 1e9);
    ro.budget_evals = cfg.get_in_range<int64_t>("budget-evals", 0, int64_t{1} << 60);
    if (ro.budget_s <= 0 && ro.budget_evals <= 0) {
      cfg.fail("budget-s", "and --budget-evals are both 0: give the run a budget");
    }
    ro.checkpoint = out / "checkpoint.bin";
    ro.checkpoint_interval_s = cfg.get_in_range<double>("checkpoint-interval-s", 0.0, 1e9);
    ro.resume = cfg.get<bool>("resume");
    ro.config_text = search_text(config_text);
    EvolverRun run(me, evaluator, ro, ranks.get());
    std::unique_ptr<BatchEvaluator> verifier;
    if (evaluator_kind == "batched" && cfg.get<bool>("verify-elites")) {
      // One thread: it verifies on the main thread while the evaluator's threads run the next
      // batch (evolver/evolver_run.h).
      verifier = make_evaluator("scalar", world, mes.num_cells, 1);
      run.set_verifier(verifier.get());
    }
    // A rank that fails (or finds another rank dead or hung) ends every rank: the last
    // checkpoint, written atomically by the root, stays as it was.
    const auto fail_all = [&](const std::exception& e) {
      std::fprintf(stderr,
                   "evoloco-evolver: rank %d of %d: error: %s\n  ending every rank; the last "
                   "checkpoint (%s) is intact: continue with --resume\n",
                   ranks->rank(), ranks->size(), e.what(), ro.checkpoint.c_str());
      std::fflush(stderr);
#ifdef EVOLOCO_HAVE_MPI
      if (mpi) MpiSession::abort(3);
#endif
    };
    // Ctrl-C / SIGTERM / SIGUSR1: the root stops after the batch and writes every output; the
    // other ranks follow the root. Under mpirun send SIGUSR1 (`kill -USR1 <mpirun pid>`):
    // mpirun forwards it to every rank, while on SIGINT or SIGTERM it ends the ranks itself.
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGUSR1, on_signal);
    if (!root) {
      try {
        run.run();
      } catch (const std::exception& e) {
        fail_all(e);
        throw;
      }
      return 0;
    }

    ArchiveInfo info;
    info.robot = world.robot_name();
    info.gait = setup.gait.name;
    info.num_inputs = shape.num_inputs;
    info.num_hidden = shape.num_hidden;
    info.num_outputs = shape.num_outputs;
    info.seed = static_cast<int64_t>(ro.seed);
    info.config_text = archive_text(config_text);

    std::unique_ptr<ProgressPublisher> publisher;
    if (!cfg.get<bool>("no-lcm")) publisher = std::make_unique<ProgressPublisher>(bus_options(cfg));
    ProgressCsv progress_csv(out / "progress.csv", run.resumed());
    const bool quiet = cfg.get<bool>("quiet");

    std::printf(
        "evoloco-evolver: gait %s, %d feet, policy %d-%d-%d (%d parameters), %d cells, "
        "batch %d, seed %llu, %d rank%s x %d threads, %s evaluator%s\n",
        setup.gait.name.c_str(), world.model().num_feet(), shape.num_inputs, shape.num_hidden,
        shape.num_outputs, shape.num_params(), mes.num_cells, mes.batch,
        static_cast<unsigned long long>(ro.seed), ranks->size(), ranks->size() > 1 ? "s" : "",
        threads, evaluator_kind.c_str(), run.resumed() ? ", resumed from checkpoint" : "");
    std::fflush(stdout);

    using clock = std::chrono::steady_clock;
    auto last_progress = clock::now() - std::chrono::hours(1);
    auto last_row = last_progress, last_archive = last_progress;
    double rate_t = run.counters().wall_s;
    int64_t rate_steps = run.counters().steps, rate_evals = run.counters().evaluations;
    double steps_per_s = 0, episodes_per_s = 0;
    bool archive_dirty = true;
    int64_t seq = 0, archive_seq = 0;
    auto progress_msg = [&](const RunCounters& c) {
      evolver_progress_t p{};
      p.utime = wall_utime();
      p.seq = seq++;
      p.gait = setup.gait.name;
      p.evaluations = c.evaluations;
      p.steps = c.steps;
      p.invalid = c.invalid;
      p.elapsed_s = c.wall_s;
      p.time_left_s = ro.budget_s > 0 ? std::max(0.0, ro.budget_s - c.wall_s) : -1;
      p.steps_per_s = steps_per_s;
      p.episodes_per_s = episodes_per_s;
      p.coverage = me.coverage();
      p.num_cells = mes.num_cells;
      p.qd_score = me.qd_score();
      p.best_fitness = me.coverage() ? me.best_fitness() : 0;
      p.best_distance_m = me.best_distance();
      return p;
    };
    auto snapshot = [&](const RunCounters& c) {
      info.evaluations = c.evaluations;
      info.steps = c.steps;
      info.wall_s = c.wall_s;
      return std::make_shared<const archive_t>(to_archive(me, info, wall_utime(), archive_seq++));
    };

    RunCounters final_counters;
    try {
      final_counters = run.run(
          [&](const RunCounters& c, int changed) {
            archive_dirty |= changed > 0;
            const auto now = clock::now();
            if (c.wall_s - rate_t >= 0.5) {
              steps_per_s = (c.steps - rate_steps) / (c.wall_s - rate_t);
              episodes_per_s = (c.evaluations - rate_evals) / (c.wall_s - rate_t);
              rate_t = c.wall_s;
              rate_steps = c.steps;
              rate_evals = c.evaluations;
            }
            if (publisher && now - last_progress >= std::chrono::milliseconds(250)) {
              publisher->set_progress(progress_msg(c));
              last_progress = now;
            }
            if (publisher && archive_dirty && now - last_archive >= std::chrono::seconds(1)) {
              publisher->set_archive(snapshot(c));
              archive_dirty = false;
              last_archive = now;
            }
            if (now - last_row >= std::chrono::seconds(1)) {
              last_row = now;
              progress_csv.add({c.wall_s, c.evaluations, c.steps, c.invalid, steps_per_s,
                                me.coverage(), me.qd_score(), me.coverage() ? me.best_fitness() : 0,
                                me.best_distance(), me.median_distance()});
              if (!quiet) {
                std::printf(
                    "[%6.1f s] evals %9lld  steps/s %7.2fM  cover %3d/%d  QD %9.1f  "
                    "best %5.2f m  median %5.2f m  invalid %4.1f%%  left %s\n",
                    c.wall_s, static_cast<long long>(c.evaluations), steps_per_s / 1e6,
                    me.coverage(), mes.num_cells, me.qd_score(), me.best_distance(),
                    me.median_distance(), 100.0 * c.invalid / std::max<int64_t>(1, c.evaluations),
                    ro.budget_s > 0
                        ? (std::to_string(static_cast<int>(std::max(0.0, ro.budget_s - c.wall_s))) +
                           " s")
                              .c_str()
                        : (std::to_string(std::max<int64_t>(0, ro.budget_evals - c.evaluations)) +
                           " evals")
                              .c_str());
                std::fflush(stdout);
              }
            }
          },
          [] { return g_stop.load(); });
    } catch (const std::exception& e) {
      fail_all(e);
      throw;
    }

    const auto& c = final_counters;
    progress_csv.add({c.wall_s, c.evaluations, c.steps, c.invalid,
                      c.wall_s > 0 ? c.steps / c.wall_s : 0, me.coverage(), me.qd_score(),
                      me.coverage() ? me.best_fitness() : 0, me.best_distance(),
                      me.median_distance()});
    const auto archive = snapshot(c);
    save_archive(out / "archive.lcmbin", *archive);
    write_cells_csv(out / "cells.csv", me);
    Summary s;
    s.gait = setup.gait.name;
    s.robust_episodes = setup.robust.episodes;
    s.seed = ro.seed;
    s.threads = threads;
    s.ranks = ranks->size();
    s.comm = ranks->stats();
    s.counters = c;
    s.coverage = me.coverage();
    s.num_cells = mes.num_cells;
    s.qd_score = me.qd_score();
    s.best_fitness = me.coverage() ? me.best_fitness() : 0;
    s.best_distance = me.best_distance();
    s.median_distance = me.median_distance();
    for (const auto& e : me.cells()) {
      s.cells_over_1m += e.filled && std::hypot(e.final_x, e.final_y) >= 1.0 ? 1 : 0;
    }
    s.archive_id = archive->archive_id;
    s.resumed = run.resumed();
    write_summary_json(out / "summary.json", s);
    if (publisher) {
      publisher->set_progress(progress_msg(c));
      publisher->set_archive(archive);
      publisher->finish();
    }
    std::printf(
        "evoloco-evolver: %lld episodes (%lld invalid), %.3g steps in %.1f s = %.3g "
        "steps/s; coverage %d/%d, QD %.1f, best %.2f m, median %.2f m; full coverage "
        "at %.1f s; %lld would-be elites verified by the reference\n  wrote "
        "%s/{archive.lcmbin,cells.csv,progress.csv,summary.json,checkpoint.bin} (archive %s)\n",
        static_cast<long long>(c.evaluations), static_cast<long long>(c.invalid),
        static_cast<double>(c.steps), c.wall_s, c.wall_s > 0 ? c.steps / c.wall_s : 0.0,
        me.coverage(), mes.num_cells, me.qd_score(), me.best_distance(), me.median_distance(),
        c.full_coverage_s, static_cast<long long>(c.verified), out.c_str(),
        archive->archive_id.c_str());
    return 0;
  });
}
