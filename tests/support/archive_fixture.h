#pragma once
// A small archive for tests: the configuration of config/evolver/<gait>.ini and small random
// policies in every other cell (seeded). Enough to exercise the controller's modes; not a
// walking archive.
#include <evoloco/archive_t.hpp>

#include <cstdint>

namespace evoloco::testing {

archive_t random_trot_archive(uint64_t seed = 9, float weight_range = 0.05f);
/// The same for config/evolver/jump.ini (the same policy shape as the trot's).
archive_t random_jump_archive(uint64_t seed = 9, float weight_range = 0.05f);

}  // namespace evoloco::testing
