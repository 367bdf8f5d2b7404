#pragma once
// Re-computes the commands of a logged run and compares them with the logged ones.
//
// A CommandProducer stands for the controller: it is fed the log in order and answers every
// ROBOT_STATE with the command it would send. verify_commands() pairs each computed command
// with the logged ROBOT_COMMAND whose state_seq names the same state and reports the first
// field that differs. `evoloco-log verify` has two producers: the controller library
// (controller/log_producer/, which re-runs a lockstep log exactly) and pd_hold
// (logger/pd_hold_producer.h, a fixed joint PD law).
//
//   CommandProducer p{.command_for = [&](const robot_state_t& s) { return controller.tick(s); }};
//   VerifyResult r = verify_commands("run-000.lcmlog", p, {});
//   if (!r.ok()) std::puts(r.summary().c_str());
#include <evoloco/joint_command_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "logger/log_reader.h"

namespace evoloco {

struct CommandProducer {
  /// The command answering this state; nullopt when the producer sends none for it.
  std::function<std::optional<joint_command_t>(const robot_state_t&)> command_for;
  /// Optional: every other logged event (archive, policy select, sim control, ...) in log
  /// order, so a controller sees the same inputs as in the run.
  std::function<void(const LogEventView&)> observe;
};

struct VerifyOptions {
  std::string state_channel = "ROBOT_STATE";
  std::string command_channel = "ROBOT_COMMAND";
  double tolerance = 0.0;      ///< absolute, per value; 0 demands bit-identical doubles
  bool compare_utime = false;  ///< the controller's clock may differ from the run's
  bool compare_seq = false;    ///< a producer started mid-run numbers its commands differently
};

struct CommandDifference {
  int64_t state_seq = 0;
  int64_t log_offset = 0;  ///< byte offset of the logged command
  std::string field;       ///< "tau_ff[3]", "mode", "num_joints", ...
  double logged = 0;
  double computed = 0;
};

struct VerifyResult {
  int64_t states = 0;           ///< ROBOT_STATE messages fed to the producer
  int64_t commands_logged = 0;  ///< ROBOT_COMMAND messages in the log
  int64_t compared = 0;         ///< pairs compared
  int64_t matched = 0;          ///< pairs equal within tolerance
  int64_t missing = 0;          ///< computed, but no logged command answers that state
  int64_t unexpected = 0;       ///< logged, but the producer computed none for that state
  int64_t undecodable = 0;      ///< state or command payloads that did not decode
  std::optional<CommandDifference> first_difference;
  std::optional<std::string> log_error;  ///< truncated or corrupt log (verified up to there)

  bool ok() const {
    return compared > 0 && matched == compared && missing == 0 && unexpected == 0 &&
           undecodable == 0 && !log_error;
  }
  std::string summary() const;
};

VerifyResult verify_commands(const std::filesystem::path& log, const CommandProducer& producer,
                             const VerifyOptions& options = {});

/// The first field where two commands differ beyond tolerance, nullopt when equal.
std::optional<CommandDifference> compare_commands(const joint_command_t& logged,
                                                  const joint_command_t& computed,
                                                  const VerifyOptions& options);

}  // namespace evoloco
