#pragma once
// Decoding a logged message of a known type. lcm-gen's decoders trust the lengths inside the
// bytes (a negative length throws out of them; FACTS.md): this catches that, and asks that the
// message fill the payload exactly.
// TODO(integrator): use core/transport/message_codec.h (decode_message) when it lands on main.
#include <cstddef>
#include <cstdint>
#include <exception>

namespace evoloco {

template <class Msg>
bool decode_exact(const uint8_t* data, size_t size, Msg& out) {
  if (size > static_cast<size_t>(INT32_MAX)) return false;
  try {
    return out.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace evoloco
