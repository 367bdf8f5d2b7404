#pragma once
// Decodes a log into one CSV file per channel: OUT/<channel>.csv with a column per field of the
// channel's type (arrays flattened: q[0]..q[11], foot_force_world[0][2]) after a first column
// log_utime (receive time, us). archive_t adds OUT/<channel>.cells.csv, one row per cell.
// The type of each message is found from its fingerprint, so any channel name works; channels
// of foreign types are listed and skipped. A truncated or corrupt log exports its valid part
// and reports where it stops.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "logger/channel_filter.h"

namespace evoloco {

struct ExportOptions {
  std::filesystem::path out_dir;
  ChannelFilter filter;
};

struct ExportResult {
  std::map<std::filesystem::path, int64_t> files;   ///< CSV written -> data rows
  std::map<std::string, int64_t> unknown_channels;  ///< channel -> messages of foreign types
  std::map<std::string, int64_t> undecodable;       ///< channel -> payloads that did not decode
  std::vector<std::string> warnings;                ///< first undecodable payload per channel
  std::optional<std::string> error;                 ///< where the log is truncated or corrupt
};

ExportResult export_csv(const std::filesystem::path& log, const ExportOptions& options);

/// The CSV file name for a channel: characters outside [A-Za-z0-9_.-] become '_'.
std::string csv_file_stem(const std::string& channel);
/// Quotes a CSV field when it holds a comma, quote or line break (RFC 4180).
std::string csv_escape(const std::string& field);

}  // namespace evoloco
