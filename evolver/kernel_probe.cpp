#include "evolver/kernel_probe.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "evolver/evaluator_bench.h"
#include "evolver/make_evaluator.h"

namespace evoloco {

namespace {

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The defaults of evoloco-bench's --seed and --evolve-evals.
constexpr uint64_t kBenchSeed = 1;
constexpr int64_t kBenchEvolveEvals = 100000;

}  // namespace

std::vector<float> bench_whole_episode_policies(const SrbdWorld& world,
                                                const MapElitesSettings& mes, uint64_t seed,
                                                int64_t evolve_evals, int* coverage) {
  const int P = world.runner().shape().num_params();
  MapElites me(mes, P);
  {
    const auto ev = make_evaluator("batched", world, mes.num_cells, 2);
    RunOptions ro;
    ro.seed = seed;
    ro.budget_evals = evolve_evals;
    EvolverRun(me, *ev, ro).run();
  }
  if (coverage) *coverage = me.coverage();
  const std::vector<float> whole =
      whole_episode_policies(me, world, mes.num_cells, world.setup().rules.steps);
  if (whole.empty()) {
    throw std::runtime_error("bench: no elite of the " + std::to_string(evolve_evals) +
                             "-episode evolution runs the whole episode; evolve longer");
  }
  return whole;
}

KernelProbe::KernelProbe(const SrbdWorld& world, const MapElitesSettings& mes, int genomes)
    : genomes_(genomes) {
  if (world.setup().robust.episodes != 1) {
    throw std::invalid_argument(
        "bench-kernel: the kernel rows of evoloco-bench are one episode per genome; this run has "
        "robust.episodes = " +
        std::to_string(world.setup().robust.episodes));
  }
  if (genomes < 1) throw std::invalid_argument("bench-kernel: genomes must be >= 1");
  workload_ = repeat_policies(
      bench_whole_episode_policies(world, mes, kBenchSeed, kBenchEvolveEvals),
      static_cast<size_t>(world.runner().shape().num_params()), static_cast<size_t>(genomes));
  out_.resize(static_cast<size_t>(genomes));
}

void KernelProbe::sample(BatchEvaluator& evaluator, int64_t run_evaluations) {
  const double c0 = process_cpu_s();
  const auto t0 = std::chrono::steady_clock::now();
  evaluator.evaluate(workload_, out_);
  KernelSample s;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.cpu_s = process_cpu_s() - c0;
  for (const auto& e : out_) s.steps += e.steps;
  s.run_evaluations = run_evaluations;
  samples_.push_back(s);
}

nlohmann::ordered_json KernelProbe::json(const RunCounters& c) const {
  nlohmann::ordered_json j;
  j["samples"] = samples_.size();
  j["genomes"] = genomes_;
  if (samples_.empty()) return j;
  double wall = 0, cpu = 0, steps = 0;
  std::vector<double> rates, cpu_rates;
  for (const auto& s : samples_) {
    wall += s.wall_s;
    cpu += s.cpu_s;
    steps += static_cast<double>(s.steps);
    rates.push_back(static_cast<double>(s.steps) / s.wall_s);
    cpu_rates.push_back(s.cpu_s > 0 ? static_cast<double>(s.steps) / s.cpu_s : 0.0);
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  const double k_wall = steps / wall, k_cpu = cpu > 0 ? steps / cpu : 0.0;
  j["steps_per_s"] = k_wall;
  j["steps_per_cpu_s"] = k_cpu;
  j["median_steps_per_s"] = median(rates);
  j["median_steps_per_cpu_s"] = median(cpu_rates);
  j["min_steps_per_s"] = *std::min_element(rates.begin(), rates.end());
  j["max_steps_per_s"] = *std::max_element(rates.begin(), rates.end());
  j["min_steps_per_cpu_s"] = *std::min_element(cpu_rates.begin(), cpu_rates.end());
  j["max_steps_per_cpu_s"] = *std::max_element(cpu_rates.begin(), cpu_rates.end());
  j["first_steps_per_s"] = rates.front();
  j["last_steps_per_s"] = rates.back();
  j["wall_s"] = wall;
  j["cpu_s"] = cpu;
  j["series"] = nlohmann::ordered_json::array();  // [run episodes, steps/s, steps/CPU-s]
  for (size_t k = 0; k < samples_.size(); ++k) {
    j["series"].push_back({samples_[k].run_evaluations, rates[k], cpu_rates[k]});
  }
  // summary.json's steps_per_s (over the run's wall_s, which continues over resumes).
  const double evo_wall = c.wall_s > 0 ? static_cast<double>(c.steps) / c.wall_s : 0;
  const double evo_cpu = c.cpu_s > 0 ? static_cast<double>(c.session_steps) / c.cpu_s : 0;
  j["evolver_steps_per_s"] = evo_wall;
  j["evolver_steps_per_cpu_s"] = evo_cpu;
  j["share_wall"] = evo_wall / k_wall;
  j["share_cpu"] = k_cpu > 0 ? evo_cpu / k_cpu : 0.0;
  return j;
}

}  // namespace evoloco
