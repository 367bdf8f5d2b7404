// Fuzz target: the authentication of incoming commands (core/security/message_auth.*), which
// runs on every datagram of ROBOT_COMMAND, ROBOT_STATE, POLICY_SELECT and SIM_CONTROL before it
// is decoded. Input: one byte n, a channel name of n % 64 bytes, then the message. With a fixed
// key, check() must not read outside the message and must call nothing authentic that this key
// did not sign; a message this key signs must check as authentic, and any one byte changed
// after signing (or another channel) must not; the replay guard must refuse a second use.
#include <cstdint>
#include <string>
#include <vector>

#include "core/security/message_auth.h"
#include "fuzz_support.h"

namespace {
std::array<uint8_t, evoloco::kKeyBytes> key() {
  std::array<uint8_t, evoloco::kKeyBytes> k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(i * 7 + 1);
  return k;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static evoloco::MessageAuthenticator auth(key());
  if (size < 1) return 0;
  const size_t n = std::min<size_t>(data[0] % 64, size - 1);
  const std::string channel(reinterpret_cast<const char*>(data + 1), n);
  // An exactly sized copy, so ASan sees any read past the message.
  const std::vector<uint8_t> message(data + 1 + n, data + size);
  evoloco::AuthTrailer trailer;
  const evoloco::AuthVerdict v = auth.check(channel, message.data(), message.size(), trailer);
  EVOLOCO_FUZZ_CHECK(v != evoloco::AuthVerdict::kAuthentic,
                     "a message nobody signed with this key checks as authentic");
  if (message.size() < 8 + evoloco::kAuthTrailerBytes) return 0;
  // Sign it as a sender would, then check, tamper and replay.
  std::vector<uint8_t> signed_msg = message;
  auth.sign(channel, signed_msg.data(), signed_msg.size(), 1'000'000);
  EVOLOCO_FUZZ_CHECK(auth.check(channel, signed_msg.data(), signed_msg.size(), trailer) ==
                         evoloco::AuthVerdict::kAuthentic,
                     "a signed message does not check");
  evoloco::ReplayGuard guard(1'000'000);
  EVOLOCO_FUZZ_CHECK(guard.accept(trailer, 1'000'000) == evoloco::AuthVerdict::kAuthentic,
                     "first use refused");
  EVOLOCO_FUZZ_CHECK(guard.accept(trailer, 1'000'000) == evoloco::AuthVerdict::kReplayed,
                     "a replay was accepted");
  std::vector<uint8_t> tampered = signed_msg;
  const size_t at = static_cast<size_t>(data[0]) * 131 % tampered.size();
  tampered[at] ^= static_cast<uint8_t>(1u << (data[0] % 8));
  EVOLOCO_FUZZ_CHECK(auth.check(channel, tampered.data(), tampered.size(), trailer) !=
                         evoloco::AuthVerdict::kAuthentic,
                     "byte %zu changed after signing, still authentic", at);
  EVOLOCO_FUZZ_CHECK(auth.check(channel + "X", signed_msg.data(), signed_msg.size(), trailer) !=
                         evoloco::AuthVerdict::kAuthentic,
                     "authentic on another channel");
  return 0;
}
