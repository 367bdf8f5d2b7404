#pragma once
// One message of every project type with every field set to a distinct, seeded value, for the
// logger's tests (export must decode them all) and its test publisher.
#include <evoloco/archive_t.hpp>
#include <evoloco/controller_status_t.hpp>
#include <evoloco/evolver_progress_t.hpp>
#include <evoloco/joint_command_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>
#include <evoloco/run_info_t.hpp>
#include <evoloco/sim_control_t.hpp>
#include <evoloco/srbd_reference_t.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace evoloco::testing {

struct SampleMessages {
  robot_state_t robot_state;
  joint_command_t joint_command;
  srbd_reference_t srbd_reference;
  controller_status_t controller_status;
  archive_t archive;  // 3 cells of 7 parameters
  evolver_progress_t evolver_progress;
  policy_select_t policy_select;
  sim_control_t sim_control;
  run_info_t run_info;
};

SampleMessages make_sample_messages(uint64_t seed);

// A robot state with 12 joints and 4 feet whose values derive from seq (for streams).
robot_state_t make_robot_state(int64_t seq, uint64_t seed);

// An encoded message (fingerprint included).
template <class Msg>
std::vector<uint8_t> encode(const Msg& msg) {
  std::vector<uint8_t> buf(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

// Channel and encoded bytes of every sample, channel = the project's channel name.
std::vector<std::pair<std::string, std::vector<uint8_t>>> encoded_samples(const SampleMessages& s);

}  // namespace evoloco::testing
