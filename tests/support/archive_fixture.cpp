#include "tests/support/archive_fixture.h"

#include <random>

#include "core/archive/archive_file.h"
#include "tests/support/subprocess.h"

namespace evoloco::testing {

namespace {

archive_t random_archive(const std::string& gait, uint64_t seed, float weight_range) {
  archive_t a{};
  a.config_text = read_text(source_path("config/evolver/" + gait + ".ini"));
  a.robot = "anymal";
  a.gait = gait;
  a.num_inputs = 26;
  a.num_hidden = 5;
  a.num_outputs = 12;
  a.activation = "tanh";
  a.seed = static_cast<int64_t>(seed);
  a.num_cells = 180;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-weight_range, weight_range);
  for (int c = 0; c < 180; ++c) {
    archive_cell_t cell{};
    cell.filled = c % 2 == 0;
    cell.heading_rad = -3.14159265358979 + (c + 0.5) * 2 * 3.14159265358979 / 180;
    cell.num_params = cell.filled ? 207 : 0;
    for (int k = 0; k < cell.num_params; ++k) cell.params.push_back(u(rng));
    a.cells.push_back(cell);
  }
  set_archive_id(a);
  return a;
}

}  // namespace

archive_t random_trot_archive(uint64_t seed, float weight_range) {
  return random_archive("trot", seed, weight_range);
}

archive_t random_jump_archive(uint64_t seed, float weight_range) {
  return random_archive("jump", seed, weight_range);
}

}  // namespace evoloco::testing
