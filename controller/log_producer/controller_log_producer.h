#pragma once
/// @file
/// The controller as a command producer for `evoloco-log verify --producer controller`: the
/// controller library built exactly as evoloco-controller builds it from its config file (the
/// same options, the same path rules: controller/controller_options.h), fed the logged
/// POLICY_SELECT and EVOLOCO_ARCHIVE events, so a lockstep run is reproduced bit for bit.
///
///   const auto kinds = {evoloco::controller_verify_producer()};
///   return evoloco::log_verify_command(argc, argv, kinds);   // logger/log_commands.h
#include <filesystem>
#include <memory>
#include <string>

#include "logger/log_commands.h"
#include "logger/verify.h"

namespace evoloco {

/// Builds the producer for `log`. `controller_config` is the controller's config file as used
/// in the run (read as `evoloco-controller --config FILE` reads it); `archive_file`, when not
/// empty, replaces its archive key (the run's --archive). The producer answers each state as
/// often as the log holds commands answering it: a lockstep robot re-sends a state nobody
/// answered yet, and a controller that saw both copies answered both.
std::shared_ptr<const CommandProducer> make_controller_log_producer(
    const std::filesystem::path& controller_config, const std::string& archive_file,
    const std::filesystem::path& log, const std::string& command_channel);

/// `--producer controller` with its options --controller_config and --archive.
VerifyProducerKind controller_verify_producer();

}  // namespace evoloco
