#pragma once
// The [map_elites] configuration keys, shared by the evolver and the evaluator benchmark.
#include "core/config/config.h"
#include "evolver/map_elites.h"

namespace evoloco {

void add_map_elites_options(po::options_description& options);
/// Reads and checks the keys; errors name key, value and origin.
MapElitesSettings map_elites_settings(const Config& config);

}  // namespace evoloco
