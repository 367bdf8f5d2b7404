#include "evolver/evaluator_bench.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <span>
#include <stdexcept>

#include "evolver/batch_evaluator.h"
#include "evolver/make_evaluator.h"
#include "evolver/rng.h"

namespace evoloco {

namespace {

double cpu_time_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// 10 significant digits, the precision the document was always written with.
double ten_digits(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.10g", v);
  return std::strtod(text, nullptr);
}

}  // namespace

void add_bench_options(po::options_description& options) {
  options.add_options()("genomes", po::value<int>()->default_value(4096),
                        "episodes per batched measurement")(
      "scalar-genomes", po::value<int>()->default_value(256), "episodes per scalar measurement")(
      "repeat", po::value<int>()->default_value(3), "timed runs per row (best is kept)")(
      "evolve-evals", po::value<int64_t>()->default_value(100000),
      "episodes of the seeded evolution that provides whole-episode elites")(
      "json", po::value<std::string>()->default_value(""), "write the figures to this file")(
      "seed", po::value<uint64_t>()->default_value(1), "seed of the evolution and random set")(
      // Keys of the evolver configs that the bench reads or accepts.
      "budget-s", po::value<double>()->default_value(0), "(evolver key, ignored)")(
      "threads", po::value<int>()->default_value(2), "(evolver key, ignored: 1 and 2 run)")(
      "out", po::value<std::string>()->default_value(""), "(evolver key, ignored)")(
      "evaluator", po::value<std::string>()->default_value(""), "(evolver key, ignored: both run)")(
      "verify-elites", po::value<bool>()->default_value(false), "(evolver key, ignored)")(
      "robust-episodes", po::value<std::string>()->default_value("1 2 4 8"),
      "ensemble sizes K to time (batched, 2 threads, whole-episode policies in generations): "
      "genome evaluations per second for each; [robust] ranges from the config");
}

BenchRow measure_evaluator(const std::string& kind, const std::string& set, int threads,
                           const SrbdWorld& world, int num_cells, const std::vector<float>& genomes,
                           int repeat, size_t chunk) {
  const auto ev = make_evaluator(kind, world, num_cells, threads);
  const size_t n = genomes.size() / ev->num_params();
  std::vector<Evaluation> out(n);
  BenchRow r{kind, set, threads, static_cast<int64_t>(n), 0, 1e30};
  for (int k = 0; k < repeat; ++k) {
    const double c0 = cpu_time_s();
    const auto t0 = std::chrono::steady_clock::now();
    const size_t P = static_cast<size_t>(ev->num_params());
    const size_t step = chunk > 0 ? chunk : n;
    for (size_t b = 0; b < n; b += step) {
      const size_t m = std::min(step, n - b);
      ev->evaluate(std::span<const float>(genomes).subspan(b * P, m * P),
                   std::span<Evaluation>(out).subspan(b, m));
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s < r.seconds) {
      r.seconds = s;
      r.cpu_seconds = cpu_time_s() - c0;
    }
  }
  for (const auto& e : out) r.steps += e.steps;
  return r;
}

std::vector<float> whole_episode_policies(const MapElites& me, const SrbdWorld& world,
                                          int num_cells, int steps) {
  const auto scalar = make_evaluator("scalar", world, num_cells, 2);
  const size_t P = static_cast<size_t>(scalar->num_params());
  std::vector<float> elites;
  for (const auto& e : me.cells()) {
    if (e.filled) elites.insert(elites.end(), e.params.begin(), e.params.end());
  }
  std::vector<Evaluation> out(elites.size() / P);
  scalar->evaluate(elites, out);
  std::vector<float> whole;
  for (size_t i = 0; i < out.size(); ++i) {
    if (out[i].valid && out[i].steps == steps) {
      whole.insert(whole.end(), elites.begin() + static_cast<std::ptrdiff_t>(i * P),
                   elites.begin() + static_cast<std::ptrdiff_t>((i + 1) * P));
    }
  }
  return whole;
}

std::vector<float> random_policies(uint64_t seed, int n, int num_params, double lo, double hi) {
  std::vector<float> random(static_cast<size_t>(n) * num_params);
  for (int i = 0; i < n; ++i) {
    Rng rng = Rng::stream(seed, 1u << 30, static_cast<uint64_t>(i));
    for (int j = 0; j < num_params; ++j)
      random[static_cast<size_t>(i) * num_params + j] = static_cast<float>(rng.uniform(lo, hi));
  }
  return random;
}

std::vector<float> repeat_policies(const std::vector<float>& pool, size_t P, size_t n) {
  std::vector<float> g(n * P);
  const size_t m = pool.size() / P;
  for (size_t i = 0; i < n; ++i) {
    std::copy_n(pool.begin() + static_cast<std::ptrdiff_t>((i % m) * P), P,
                g.begin() + static_cast<std::ptrdiff_t>(i * P));
  }
  return g;
}

std::string load_average_text() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

const BenchRow& BenchReport::row(const std::string& evaluator, const std::string& set,
                                 int threads) const {
  for (const BenchRow& r : rows) {
    if (r.evaluator == evaluator && r.set == set && r.threads == threads) return r;
  }
  throw std::logic_error("bench: missing row");
}

void print_bench_report(const BenchReport& b, std::FILE* out) {
  const double T = b.steps_per_episode;
  std::fprintf(out, "load average before %s, after %s\n", b.load_before.c_str(),
               b.load_after.c_str());
  std::fprintf(out, "%-8s %-12s %7s %9s %11s %8s %12s %14s %12s %13s\n", "eval", "set", "threads",
               "episodes", "steps", "s", "steps/s", "full-ep eq/s", "episodes/s", "steps/CPU-s");
  for (const BenchRow& r : b.rows) {
    std::fprintf(out, "%-8s %-12s %7d %9lld %11lld %8.3f %11.2fM %14.0f %12.0f %12.2fM\n",
                 r.evaluator.c_str(), r.set.c_str(), r.threads, static_cast<long long>(r.episodes),
                 static_cast<long long>(r.steps), r.seconds, r.steps_per_s() / 1e6,
                 r.steps_per_s() / T, r.episodes / r.seconds, r.steps_per_cpu_s() / 1e6);
  }
  std::fprintf(out, "robust ensembles (batched, 2 threads, whole-episode policies, batch %zu%s):\n",
               b.batch, b.legs_from_urdf ? ", legs urdf" : "");
  std::fprintf(out, "%4s %16s %14s %12s %22s\n", "K", "genome evals/s", "episodes/s", "steps/s",
               "genome evals/CPU-s");
  for (const RobustBenchRow& r : b.robust) {
    std::fprintf(out, "%4d %16.0f %14.0f %11.2fM %22.0f\n", r.episodes,
                 r.row.episodes / r.row.seconds, r.episodes * r.row.episodes / r.row.seconds,
                 r.row.steps_per_s() / 1e6, r.row.episodes / r.row.cpu_seconds);
  }
  const BenchRow& best = b.row("batched", "whole", 2);
  const BenchRow& ref = b.row("scalar", "whole", 2);
  std::fprintf(out,
               "batched / scalar (whole episodes, 2 threads): %.1fx; %.1f M steps/s = %.0f "
               "full episodes/s\n",
               best.steps_per_s() / ref.steps_per_s(), best.steps_per_s() / 1e6,
               best.steps_per_s() / T);
}

nlohmann::ordered_json bench_json(const BenchReport& b) {
  const double T = b.steps_per_episode;
  const BenchRow& best = b.row("batched", "whole", 2);
  const BenchRow& ref = b.row("scalar", "whole", 2);
  nlohmann::ordered_json doc = {{"steps_per_s", ten_digits(best.steps_per_s())},
                                {"full_episodes_per_s", ten_digits(best.steps_per_s() / T)},
                                {"scalar_steps_per_s", ten_digits(ref.steps_per_s())},
                                {"steps_per_episode", b.steps_per_episode},
                                {"gait", b.gait},
                                {"whole_episode_policies", b.whole_episode_policies},
                                {"lanes", b.lanes},
                                {"load_before", b.load_before},
                                {"load_after", b.load_after},
                                {"rows", nlohmann::ordered_json::array()},
                                {"robust", nlohmann::ordered_json::array()}};
  for (const BenchRow& r : b.rows) {
    doc["rows"].push_back({{"evaluator", r.evaluator},
                           {"set", r.set},
                           {"threads", r.threads},
                           {"episodes", r.episodes},
                           {"steps", r.steps},
                           {"seconds", ten_digits(r.seconds)},
                           {"steps_per_s", ten_digits(r.steps_per_s())},
                           {"full_episodes_per_s", ten_digits(r.steps_per_s() / T)},
                           {"episodes_per_s", ten_digits(r.episodes / r.seconds)},
                           {"cpu_seconds", ten_digits(r.cpu_seconds)},
                           {"steps_per_cpu_s", ten_digits(r.steps_per_cpu_s())}});
  }
  for (const RobustBenchRow& r : b.robust) {
    doc["robust"].push_back(
        {{"episodes", r.episodes},
         {"genome_evals_per_s", ten_digits(r.row.episodes / r.row.seconds)},
         {"genome_evals_per_cpu_s", ten_digits(r.row.episodes / r.row.cpu_seconds)},
         {"steps_per_s", ten_digits(r.row.steps_per_s())},
         {"seconds", ten_digits(r.row.seconds)}});
  }
  return doc;
}

}  // namespace evoloco
