#pragma once
// Decoding a logged message of a known type: through the project's validating decode path
// (core/transport/message_codec.h), which checks every length before lcm-gen's decoder runs.
#include <cstddef>
#include <cstdint>

#include "core/transport/message_codec.h"

namespace evoloco {

template <class Msg>
bool decode_exact(const uint8_t* data, size_t size, Msg& out) {
  return decode_message(data, size, out) == DecodeStatus::kOk;
}

}  // namespace evoloco
