#pragma once
// What a log holds: per-channel statistics (messages, rate, bytes, seq gaps), duration, the run
// description of its first event, and where it is truncated or corrupt.
#include <evoloco/run_info_t.hpp>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "logger/channel_stats.h"

namespace evoloco {

struct LogSummary {
  std::filesystem::path path;  ///< the (first) file
  int files = 1;               ///< files summarised together (a rotated set)
  ChannelStatsTable channels;
  int64_t events = 0;
  int64_t valid_bytes = 0;
  int64_t file_size = 0;
  std::optional<run_info_t> run_info;  ///< first EVOLOCO_RUN_INFO event, when it decodes
  std::optional<std::string> error;    ///< "FILE: byte offset N: ..." for a bad log

  void print(std::FILE* out) const;
};

LogSummary summarize_log(const std::filesystem::path& log);

/// One summary over the files of a rotated set, in the given order: seq gaps are counted across
/// file boundaries; errors of several files are joined with "; ".
LogSummary summarize_logs(const std::vector<std::filesystem::path>& logs);

}  // namespace evoloco
