// Fuzz target: the evolver's checkpoint reader (evolver/evolver_run.*: read_checkpoint, then
// from_archive into a run of the seed corpus's shape, as EvolverRun's resume does). Anything
// but std::runtime_error / std::invalid_argument (their documented errors) is a finding.
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "evolver/evolver_run.h"
#include "evolver/map_elites.h"
#include "fuzz_support.h"

namespace {
// The shape of the seeds (tests/fuzz/make-seeds: trot.ini with 6 cells): 26-5-12 network.
constexpr int kCells = 6;
constexpr int kParams = 5 * (26 + 1) + 12 * (5 + 1);
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  evoloco::Checkpoint ck;
  try {
    ck = evoloco::read_checkpoint(in, "fuzz");
  } catch (const std::runtime_error&) {
    return 0;
  }
  EVOLOCO_FUZZ_CHECK(static_cast<int>(ck.cells.cells.size()) == ck.cells.num_cells, "cells");
  evoloco::MapElitesSettings settings;
  settings.num_cells = kCells;
  evoloco::MapElites me(settings, kParams);
  try {
    evoloco::from_archive(me, ck.cells);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  for (const auto& e : me.cells()) {
    EVOLOCO_FUZZ_CHECK(!e.filled || static_cast<int>(e.params.size()) == kParams, "params");
  }
  return 0;
}
