#include "evolver/map_elites.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/archive/archive_file.h"
#include "evolver/rng.h"
#include "evolver/rng_lanes.h"
#include "evolver/worker_pool.h"

namespace evoloco {

MapElites::MapElites(const MapElitesSettings& settings, int num_params)
    : s_(settings), num_params_(num_params), cells_(settings.num_cells) {
  if (s_.num_cells < 1 || s_.batch < 1 || num_params < 1) {
    throw std::invalid_argument("MAP-Elites: cells, batch and parameters must be >= 1");
  }
  if (!(s_.lo < s_.hi) || !(s_.init_lo <= s_.init_hi)) {
    throw std::invalid_argument("MAP-Elites: bounds must satisfy lo < hi, init_lo <= init_hi");
  }
}

void MapElites::make_batch(uint64_t seed, int64_t generation, std::vector<float>& genomes,
                           WorkerPool* pool) const {
  make_genomes(seed, generation, 0, s_.batch, genomes, pool);
}

void MapElites::make_genomes(uint64_t seed, int64_t generation, int first, int count,
                             std::vector<float>& genomes, WorkerPool* pool) const {
  if (first < 0 || count < 0 || first + count > s_.batch) {
    throw std::invalid_argument("MAP-Elites: genomes " + std::to_string(first) + " + " +
                                std::to_string(count) + " outside the batch of " +
                                std::to_string(s_.batch));
  }
  const size_t P = num_params_;
  genomes.resize(static_cast<size_t>(count) * P);
  std::vector<int> filled;
  for (int c = 0; c < s_.num_cells; ++c) {
    if (cells_[c].filled) filled.push_back(c);
  }
  const bool random =
      static_cast<double>(filled.size()) < s_.random_fraction * s_.num_cells || filled.empty();
  const ZigguratTables& zig = ZigguratTables::get();
  const double sigma_iso = s_.sigma_iso;
  const float lo = s_.lo, hi = s_.hi;
  // Genome k of Iso+LineDD: from parents x, y, the line factor and its P normals n[j * stride]
  // (drawn from its stream after the parents and the line factor: parents()),
  // x + sigma_iso n + line (y - x), clamped.
  const auto vary = [&](int k, const float* x, const float* y, double line, const double* n,
                        size_t stride) {
    float* g = genomes.data() + static_cast<size_t>(k) * P;
    for (size_t j = 0; j < P; ++j) {
      const double v = x[j] + sigma_iso * n[j * stride] + line * (y[j] - x[j]);
      g[j] = std::clamp(static_cast<float>(v), lo, hi);
    }
  };
  const auto parents = [&](int k, const float*& x, const float*& y, double& line) {
    Rng rng =
        Rng::stream(seed, static_cast<uint64_t>(generation), static_cast<uint64_t>(first + k));
    x = cells_[filled[rng.below(filled.size())]].params.data();
    y = cells_[filled[rng.below(filled.size())]].params.data();
    line = s_.sigma_line * rng.normal_zig(zig);
    return rng;
  };
  const auto make = [&](int k, std::vector<double>& normals) {
    if (random) {
      Rng rng =
          Rng::stream(seed, static_cast<uint64_t>(generation), static_cast<uint64_t>(first + k));
      float* g = genomes.data() + static_cast<size_t>(k) * P;
      for (size_t j = 0; j < P; ++j) g[j] = static_cast<float>(rng.uniform(s_.init_lo, s_.init_hi));
      return;
    }
    const float *x, *y;
    double line;
    Rng rng = parents(k, x, y, line);
    // The draws first (the random stream is sequential), then the arithmetic, which then
    // vectorises. GCC contracts it into FMAs (its default for C++, also with -std=c++20); both
    // paths run this one expression in vary(), so they contract it alike.
    for (size_t j = 0; j < P; ++j) normals[j] = rng.normal_zig(zig);
    vary(k, x, y, line, normals.data(), 1);
  };
#ifdef EVOLOCO_RNG_LANES
  // Genomes k0 .. k0 + 7 (fewer at the end) made together: their normals drawn side by side
  // (evolver/rng_lanes.h), the same numbers as make().
  const int unit = random ? 1 : RngLanes8::kLanes;  // genomes per work item
  const auto make8 = [&](int k0, std::vector<double>& normals, RngLanes8& lanes) {
    constexpr int L = RngLanes8::kLanes;
    const int m = std::min(L, count - k0);
    const float* x[L];
    const float* y[L];
    double line[L];
    for (int l = 0; l < L; ++l) lanes.set(l, l < m ? parents(k0 + l, x[l], y[l], line[l]) : Rng(0));
    lanes.normals(zig, static_cast<int>(P), normals.data());
    for (int l = 0; l < m; ++l) vary(k0 + l, x[l], y[l], line[l], normals.data() + l * P, 1);
  };
#else
  const int unit = 1;
  struct RngLanes8 {};
#endif
  const auto run_unit = [&](int k0, std::vector<double>& normals, RngLanes8& lanes) {
#ifdef EVOLOCO_RNG_LANES
    if (!random) return make8(k0, normals, lanes);
#endif
    (void)lanes;
    make(k0, normals);
  };
  const size_t normals_size = P * static_cast<size_t>(unit);
  if (!pool || pool->workers() == 0) {
    std::vector<double> normals(normals_size);
    RngLanes8 lanes;
    for (int k = 0; k < count; k += unit) run_unit(k, normals, lanes);
    return;
  }
  const int parts = pool->workers() + 1;
  pool->run([&](int part) {
    std::vector<double> normals(normals_size);
    RngLanes8 lanes;
    for (int k = part * unit; k < count; k += parts * unit) run_unit(k, normals, lanes);
  });
}

bool MapElites::improves(const Evaluation& e) const {
  if (!e.valid || !std::isfinite(e.fitness)) return false;
  if (e.cell < 0 || e.cell >= s_.num_cells) return false;
  const Elite& c = cells_[e.cell];
  return !c.filled || e.fitness > c.fitness;
}

int MapElites::insert(std::span<const float> genomes, std::span<const Evaluation> evals,
                      std::vector<int>* changed_cells) {
  const size_t P = num_params_;
  int changed = 0;
  std::vector<char> touched;
  if (changed_cells) touched.assign(static_cast<size_t>(s_.num_cells), 0);
  for (size_t i = 0; i < evals.size(); ++i) {
    const Evaluation& e = evals[i];
    if (!improves(e)) continue;
    Elite& c = cells_[e.cell];
    c.filled = true;
    c.fitness = e.fitness;
    c.heading = e.heading;
    c.final_x = e.final_x;
    c.final_y = e.final_y;
    c.final_yaw = e.final_yaw;
    c.params.assign(genomes.begin() + i * P, genomes.begin() + (i + 1) * P);
    ++changed;
    if (changed_cells) touched[static_cast<size_t>(e.cell)] = 1;
  }
  if (changed_cells) {
    changed_cells->clear();
    for (int c = 0; c < s_.num_cells; ++c) {
      if (touched[static_cast<size_t>(c)]) changed_cells->push_back(c);
    }
  }
  return changed;
}

int MapElites::coverage() const {
  return static_cast<int>(
      std::count_if(cells_.begin(), cells_.end(), [](auto& c) { return c.filled; }));
}

double MapElites::qd_score() const {
  double q = 0;
  for (const auto& c : cells_) {
    if (c.filled) q += std::max(0.0, c.fitness - s_.fitness_offset);
  }
  return q;
}

double MapElites::best_fitness() const {
  double b = -std::numeric_limits<double>::infinity();
  for (const auto& c : cells_) {
    if (c.filled) b = std::max(b, c.fitness);
  }
  return b;
}

double MapElites::best_distance() const {
  double b = 0;
  for (const auto& c : cells_) {
    if (c.filled) b = std::max(b, std::hypot(c.final_x, c.final_y));
  }
  return b;
}

double MapElites::median_distance() const {
  std::vector<double> d;
  for (const auto& c : cells_) {
    if (c.filled) d.push_back(std::hypot(c.final_x, c.final_y));
  }
  if (d.empty()) return 0;
  std::sort(d.begin(), d.end());
  const size_t n = d.size();
  return n % 2 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
}

archive_t to_archive(const MapElites& me, const ArchiveInfo& info, int64_t utime, int64_t seq) {
  archive_t a;
  a.utime = utime;
  a.seq = seq;
  a.robot = info.robot;
  a.gait = info.gait;
  a.num_inputs = info.num_inputs;
  a.num_hidden = info.num_hidden;
  a.num_outputs = info.num_outputs;
  a.activation = info.activation;
  a.seed = info.seed;
  a.evaluations = info.evaluations;
  a.steps = info.steps;
  a.wall_s = info.wall_s;
  a.config_text = info.config_text;
  a.num_cells = me.settings().num_cells;
  a.cells.resize(a.num_cells);
  for (int i = 0; i < a.num_cells; ++i) {
    const Elite& e = me.cells()[i];
    archive_cell_t& c = a.cells[i];
    c.filled = e.filled;
    c.fitness = e.fitness;
    c.heading_rad = e.heading;
    c.final_x = e.final_x;
    c.final_y = e.final_y;
    c.final_yaw = e.final_yaw;
    c.num_params = e.filled ? static_cast<int>(e.params.size()) : 0;
    if (e.filled) c.params = e.params;
  }
  set_archive_id(a);
  return a;
}

void from_archive(MapElites& me, const archive_t& a) {
  if (a.num_cells != me.settings().num_cells) {
    throw std::invalid_argument("MAP-Elites: archive has " + std::to_string(a.num_cells) +
                                " cells, the run " + std::to_string(me.settings().num_cells));
  }
  auto& cells = me.mutable_cells();
  for (int i = 0; i < a.num_cells; ++i) {
    const archive_cell_t& c = a.cells[i];
    Elite& e = cells[i];
    e = Elite{};
    if (!c.filled) continue;
    if (c.num_params != me.num_params()) {
      throw std::invalid_argument("MAP-Elites: archive cell " + std::to_string(i) + " has " +
                                  std::to_string(c.num_params) + " parameters, the run " +
                                  std::to_string(me.num_params()));
    }
    e.filled = true;
    e.fitness = c.fitness;
    e.heading = c.heading_rad;
    e.final_x = c.final_x;
    e.final_y = c.final_y;
    e.final_yaw = c.final_yaw;
    e.params = c.params;
  }
}

}  // namespace evoloco
