#pragma once
/// @file
/// evoloco-logger's options and what it derives from them: the recorder's settings, the run
/// info recorded as the first event of every log, the bus URL with a large socket buffer, and
/// the report printed when it stops.
#include <evoloco/run_info_t.hpp>

#include <cstdio>
#include <string>

#include "core/config/config.h"
#include "core/transport/lcm_bus.h"
#include "logger/recorder.h"

namespace evoloco {

/// `pattern` with strftime codes replaced by the local time (as given when it expands to "").
std::string expand_time(const std::string& pattern);

/// The logger must not lose what the bus delivers while it waits for a CPU: a udpm URL without
/// recv_buf_size gets one of `bytes` (0: LCM's default). An empty URL is LCM_DEFAULT_URL or the
/// project's default first.
BusOptions with_socket_buffer(BusOptions bus, int bytes);

/// out, log.*, channels.*, buffer.*, run.* (config/logger.ini documents every key).
void add_recorder_options(po::options_description& options);

/// The recorder's settings from those options (the file stem with its strftime codes expanded).
RecorderOptions recorder_options(const Config& cfg);

/// The run info of this process: command line, effective configuration, the run.configs files
/// and the robot description (run.robot) with its name.
run_info_t recorder_run_info(const Config& cfg, int argc, const char* const* argv);

/// Why it stopped (signal, write error or duration), the files written, per-channel statistics
/// and a warning when messages were dropped.
void print_recorder_report(const Recorder& recorder, int signal_number, std::FILE* out);

}  // namespace evoloco
