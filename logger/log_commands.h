#pragma once
/// @file
/// The subcommands of `evoloco-log` (stats, export, replay, verify) as library functions, so the
/// program is a thin dispatcher. Each takes the subcommand's own argv ("evoloco-log COMMAND"
/// then its options, as log_subcommand_args() builds it) and returns the exit status: 0 fine,
/// 1 the log is truncated or corrupt (the valid part was processed) or verify found a
/// difference; bad usage throws ConfigError (run_main turns it into status 2).
///
/// verify knows one command producer of its own, pd_hold (logger/pd_hold_producer.h). Others
/// (the controller library: controller/log_producer/) are passed in as VerifyProducerKind, so
/// logger/ does not depend on the controller.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/config/config.h"
#include "logger/verify.h"

namespace evoloco {

/// A command producer `evoloco-log verify --producer NAME` can build.
struct VerifyProducerKind {
  std::string name;  ///< the value of --producer
  /// Adds the producer's own options (e.g. --controller_config) to verify's.
  std::function<void(po::options_description&)> add_options;
  /// Builds the producer for this log from the parsed options. The returned object owns
  /// everything its functions use.
  std::function<std::shared_ptr<const CommandProducer>(
      const Config& cfg, const std::filesystem::path& log, const VerifyOptions& options)>
      make;
};

/// Splits `evoloco-log COMMAND ARGS...` into the subcommand's argv: "evoloco-log COMMAND",
/// then ARGS, with `--log` put before each bare argument ahead of the first option (one log;
/// several for stats).
std::vector<std::string> log_subcommand_args(int argc, const char* const* argv);

int log_stats_command(int argc, const char* const* argv);
int log_export_command(int argc, const char* const* argv);
int log_replay_command(int argc, const char* const* argv);
/// verify with pd_hold and the given extra producers.
int log_verify_command(int argc, const char* const* argv,
                       const std::vector<VerifyProducerKind>& producers);

/// The `--log LOG` option and its value (ConfigError when missing), shared by the subcommands
/// here and in other modules (viewer/replay_command.h).
void add_log_option(Config& cfg);
std::string log_path(const Config& cfg);

}  // namespace evoloco
