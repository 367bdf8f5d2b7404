#pragma once
/// @file
/// What evoloco-launch reads from its INI file (docs/launch.md): the launcher's own options and,
/// for each process it knows (simulator, controller, logger, evolver, spy, in start order),
/// NAME.run, NAME.program, NAME.args, NAME.on_exit, NAME.max_restarts and NAME.start_delay, turned
/// into the supervisor's process specs.
#include <filesystem>
#include <vector>

#include "core/config/config.h"
#include "tools/launch/supervisor.h"

namespace evoloco {

/// spy, launch.grace, launch.duration, security.key_file and the per-process keys.
void add_launch_options(po::options_description& options);

/// launch.grace and launch.duration.
SupervisorOptions supervisor_options(const Config& cfg);

/// The processes to start, in start order. In program and args ${bin} is `bin`, ${build} its
/// parent and ${source} `source_dir`; a bare program name is looked up in `bin`, a path relative
/// to the current directory, then the project. ConfigError names the key of a program that does
/// not exist, a bad on_exit, or that no process is to start.
std::vector<ProcessSpec> launch_processes(const Config& cfg, const std::filesystem::path& bin,
                                          const std::filesystem::path& source_dir);

/// The directory of the running program (/proc/self/exe), the current directory if unknown.
std::filesystem::path launcher_dir();

}  // namespace evoloco
