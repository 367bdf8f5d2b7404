#pragma once
/// @file
/// evoloco-timing-bench's options (docs/timing.md has the table) and the BenchOptions they give.
#include <filesystem>

#include "core/config/config.h"
#include "tools/timing/timing_bench.h"

namespace evoloco {

/// duration-s, warmup-s, load, idle, json, work-dir, archive, headings, heading-s,
/// fifo-priority, lock-memory, controller-cpu, simulator-cpu, control-mode (the bus options are
/// added by the caller).
void add_timing_bench_options(po::options_description& options);

/// The phases' settings: work_dir beside `json` unless given, the archive resolved (ConfigError
/// when missing), the CPUs checked against this machine's (a one-CPU machine runs the controller
/// on any CPU), the URL (LCM_DEFAULT_URL, else the project's default), a channel suffix of its
/// own unless one is given, the programs beside this one and `source_dir` for their configs.
BenchOptions timing_bench_options(const Config& cfg, const std::filesystem::path& json,
                                  const std::filesystem::path& source_dir);

}  // namespace evoloco
