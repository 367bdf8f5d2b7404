// evoloco-evolver: MAP-Elites over SRBD locomotion policies. Writes the archive (LCM-encoded
// archive_t), cells.csv, progress.csv, summary.json and a checkpoint into --out, and publishes
// EVOLOCO_PROGRESS and EVOLOCO_ARCHIVE over LCM. Under mpirun (builds with MPI) the ranks share
// every batch; rank 0 owns the archive and writes every output (docs/cluster.md).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "core/config/config.h"
#include "core/srbd/srbd_config.h"
#include "core/transport/lcm_bus.h"
#include "evolver/evolver_reporter.h"
#include "evolver/evolver_run.h"
#include "evolver/kernel_probe.h"
#include "evolver/map_elites_options.h"
#include "evolver/progress_publisher.h"
#include "evolver/ranks.h"
#include "evolver/run_config.h"
#ifdef EVOLOCO_HAVE_MPI
#include "evolver/mpi_ranks.h"
#endif

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop = true;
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
    add_evolver_run_options(cfg.options());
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

    const PolicyShape shape = world.runner().shape();
    MapElites me(mes, shape.num_params());
    const RunEvaluators evaluators = make_run_evaluators(cfg, world, mes.num_cells, threads);
    const RunOptions ro = evolver_run_options(cfg, out);
    EvolverRun run(me, *evaluators.evaluator, ro, ranks.get());
    if (evaluators.verifier) run.set_verifier(evaluators.verifier.get());
    // A rank that fails (or finds another rank dead or hung) ends every rank: the last
    // checkpoint, written atomically by the root, stays as it was.
    const auto fail_all = [&](const std::exception& e) {
      print_rank_failure(ranks->rank(), ranks->size(), e, ro.checkpoint);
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

    const ArchiveInfo info =
        archive_info(world, setup.gait.name, ro.seed, archive_config_text(cfg.effective_text()));
    std::unique_ptr<ProgressPublisher> publisher;
    if (!cfg.get<bool>("no-lcm")) publisher = std::make_unique<ProgressPublisher>(bus_options(cfg));
    EvolverReporter reporter(me, ro, info, out, run.counters(), run.resumed(), std::move(publisher),
                             cfg.get<bool>("quiet"));
    print_run_banner({setup.gait.name, world.model().num_feet(), shape, mes.num_cells, mes.batch,
                      ro.seed, ranks->size(), threads, evaluators.kind, run.resumed()});

    // --bench-kernel N: the kernel timed on the run's evaluator before, N - 2 times during
    // (spread over --budget-evals, else every 1 M episodes) and after the run.
    const int bench_kernel = cfg.get_in_range<int>("bench-kernel", 0, 1000);
    if (bench_kernel == 1) cfg.fail("bench-kernel", "must be 0 (off) or >= 2 (before and after)");
    std::optional<KernelProbe> probe;
    if (bench_kernel >= 2) {
      if (evaluators.kind != "batched") cfg.fail("bench-kernel", "needs --evaluator batched");
      probe.emplace(world, mes, cfg.get_in_range<int>("bench-kernel-genomes", 1, 10000000));
      probe->sample(*evaluators.evaluator, run.counters().evaluations);
      const int64_t every = ro.budget_evals > 0
                                ? std::max<int64_t>(mes.batch, ro.budget_evals / (bench_kernel - 1))
                                : 1000000;
      if (bench_kernel > 2) {
        run.set_pause(every,
                      [&] { probe->sample(*evaluators.evaluator, run.counters().evaluations); });
      }
    }

    RunCounters final_counters;
    try {
      final_counters =
          run.run([&](const RunCounters& c, int changed) { reporter.on_batch(c, changed); },
                  [] { return g_stop.load(); });
    } catch (const std::exception& e) {
      fail_all(e);
      throw;
    }

    Summary s;
    s.gait = setup.gait.name;
    s.robust_episodes = setup.robust.episodes;
    s.seed = ro.seed;
    s.threads = threads;
    s.ranks = ranks->size();
    s.comm = ranks->stats();
    s.resumed = run.resumed();
    if (probe) {
      probe->sample(*evaluators.evaluator, final_counters.evaluations);
      s.kernel = probe->json(final_counters);
    }
    reporter.finish(final_counters, s);
    return 0;
  });
}
