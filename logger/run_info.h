#pragma once
// The run description that opens every log file (channel EVOLOCO_RUN_INFO): who wrote it,
// versions, host, command line, the configs in use (as text), robot, archive id when seen.
#include <evoloco/run_info_t.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace evoloco {

inline constexpr const char* kRunInfoChannel = "EVOLOCO_RUN_INFO";

/// "0.1.0 (git 1a2b3c4)" - the project version and the git revision it was built from.
std::string evoloco_version();

/// Starts a run_info_t with process, version, utime and the entries every run has: hostname,
/// pid, command_line, and versions of LCM, Boost and the compiler.
run_info_t make_run_info(const std::string& process, int argc, const char* const argv[]);

/// Sets key to value, replacing an existing entry of that key. Returns true when it changed.
bool set_entry(run_info_t& info, const std::string& key, const std::string& value);
/// The value of key, "" when absent.
std::string entry(const run_info_t& info, const std::string& key);

/// Copies another process's run info into info as "<process>/version" and "<process>/<key>"
/// entries, so a log names every process of the run. Returns true when anything changed.
bool merge_process_run_info(run_info_t& info, const run_info_t& other);

/// Adds "config:<path>" = the file's text. Throws std::runtime_error naming an unreadable file.
void add_config_file(run_info_t& info, const std::filesystem::path& path);

}  // namespace evoloco
