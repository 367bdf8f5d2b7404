#pragma once
/// @file
/// evoloco-robustness's own options on top of the tracker's (tools/tracking/track_setup.h):
/// cell_stride, scenarios, list-scenarios, loop, seed and trace, and the RobustnessOptions they
/// give.
#include "core/config/config.h"
#include "tools/robustness/robustness_suite.h"
#include "tools/tracking/track_setup.h"

namespace evoloco {

/// Adds cell_stride, scenarios, list-scenarios, loop, seed and trace.
void add_robustness_options(po::options_description& options);

/// The suite's options: the cells (every cell_stride-th filled cell with --cells all), the
/// scenarios by name (from `all`), the loops, threads, the seed and the walk. ConfigError
/// names the key when a value selects nothing or names what does not exist.
RobustnessOptions robustness_options(const Config& cfg, const TrackSetup& setup,
                                     const std::vector<Scenario>& all);

}  // namespace evoloco
