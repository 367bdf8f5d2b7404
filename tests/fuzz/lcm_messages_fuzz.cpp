// Fuzz target: every LCM type of lcmtypes/ through the project's one decode path
// (core/transport/message_codec.h: decode_message, the length checks generated from the .lcm
// files before lcm-gen's decoder). The input is a message payload as it arrives in a datagram
// or a log event (fingerprint first), and every type is tried on it:
//  - decode_message never crashes or throws (it is noexcept; a throw would terminate);
//  - a type whose fingerprint is not the first 8 bytes says kForeignFingerprint (or
//    kTruncated when there are fewer than 8);
//  - what decodes (kOk) encodes back to exactly the same bytes, so nothing was accepted that
//    the type cannot say.
#include <evoloco/archive_cell_t.hpp>
#include <evoloco/archive_t.hpp>
#include <evoloco/auth_t.hpp>
#include <evoloco/controller_status_t.hpp>
#include <evoloco/evolver_progress_t.hpp>
#include <evoloco/joint_command_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>
#include <evoloco/run_info_t.hpp>
#include <evoloco/sim_control_t.hpp>
#include <evoloco/srbd_reference_t.hpp>

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/transport/message_codec.h"
#include "fuzz_support.h"

namespace {

template <class Msg>
void try_type(const uint8_t* data, size_t size) {
  Msg msg;
  const evoloco::DecodeStatus status = evoloco::decode_message(data, size, msg);
  uint64_t fp = 0;
  for (size_t i = 0; i < 8 && i < size; ++i) fp = (fp << 8) | data[i];
  const bool ours = size >= 8 && fp == static_cast<uint64_t>(Msg::getHash());
  if (!ours) {
    EVOLOCO_FUZZ_CHECK(status == (size < 8 ? evoloco::DecodeStatus::kTruncated
                                           : evoloco::DecodeStatus::kForeignFingerprint),
                       "%s: status %d for a message that is not of this type", Msg::getTypeName(),
                       static_cast<int>(status));
    return;
  }
  if (status != evoloco::DecodeStatus::kOk) return;
  const int n = msg.getEncodedSize();
  EVOLOCO_FUZZ_CHECK(n >= 0 && static_cast<size_t>(n) == size,
                     "%s: decoded from %zu bytes, encodes to %d", Msg::getTypeName(), size, n);
  std::vector<uint8_t> again(static_cast<size_t>(n));
  EVOLOCO_FUZZ_CHECK(msg.encode(again.data(), 0, n) == n, "%s: encode failed", Msg::getTypeName());
  EVOLOCO_FUZZ_CHECK(std::memcmp(again.data(), data, size) == 0,
                     "%s: decoded message re-encodes to different bytes", Msg::getTypeName());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try_type<evoloco::robot_state_t>(data, size);
  try_type<evoloco::joint_command_t>(data, size);
  try_type<evoloco::srbd_reference_t>(data, size);
  try_type<evoloco::controller_status_t>(data, size);
  try_type<evoloco::archive_t>(data, size);
  try_type<evoloco::archive_cell_t>(data, size);
  try_type<evoloco::evolver_progress_t>(data, size);
  try_type<evoloco::policy_select_t>(data, size);
  try_type<evoloco::sim_control_t>(data, size);
  try_type<evoloco::run_info_t>(data, size);
  try_type<evoloco::auth_t>(data, size);
  return 0;
}
