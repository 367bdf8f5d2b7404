// SRBD test fixtures shared by the evaluator tests: a shipped evolver config's setup and seeded
// random genomes.
#pragma once

#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "core/srbd/srbd_config.h"
#include "tests/support/subprocess.h"

namespace evoloco::testing {

/// The setup of config/evolver/NAME, read through the product's path (srbd_setup_from_text).
inline SrbdSetup config_setup(const std::string& name) {
  std::ifstream in(source_path("config/evolver/" + name));
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  return srbd_setup_from_text(text, source_path("config/evolver"));
}

/// n genomes of P parameters, uniform in [-range, range], from seed.
inline std::vector<float> random_genomes(int n, int P, float range, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-range, range);
  std::vector<float> g(static_cast<size_t>(n) * P);
  for (auto& x : g) x = u(rng);
  return g;
}

}  // namespace evoloco::testing
