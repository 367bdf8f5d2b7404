// make_hostile: each kind of hostile message is what it says, as the validating decode path and
// the authenticator classify it; the same seed gives the same bytes.
#include "tools/hostile/hostile_traffic.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/security/message_auth.h"
#include "core/transport/message_codec.h"
#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

using testing::encode;

std::deque<std::vector<uint8_t>> recent_commands(MessageAuthenticator* signer) {
  std::deque<std::vector<uint8_t>> q;
  for (int i = 0; i < 300; ++i) {
    auto c = testing::make_sample_messages(static_cast<uint64_t>(i)).joint_command;
    c.num_joints = 12;
    for (auto* v : {&c.tau_ff, &c.q_des, &c.qd_des, &c.kp, &c.kd}) v->resize(12, 0.5);
    c.seq = i;
    auto b = encode(c);
    if (signer) signer->sign("ROBOT_COMMAND", b.data(), b.size(), 1000 + i);
    q.push_back(b);
  }
  return q;
}

TEST(HostileTraffic, MalformedKindsAreRefusedByTheDecodePath) {
  const auto recent = recent_commands(nullptr);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 500; ++i) {
    joint_command_t c;
    const auto random = make_hostile(HostileKind::kRandom, "ROBOT_COMMAND", recent, rng);
    EXPECT_NE(decode_message(random.data(), random.size(), c), DecodeStatus::kOk);
    const auto cut = make_hostile(HostileKind::kTruncated, "ROBOT_COMMAND", recent, rng);
    EXPECT_EQ(decode_message(cut.data(), cut.size(), c), DecodeStatus::kTruncated);
    const auto bad = make_hostile(HostileKind::kBadLength, "ROBOT_COMMAND", recent, rng);
    EXPECT_EQ(decode_message(bad.data(), bad.size(), c), DecodeStatus::kBadLength);
    const auto nan = make_hostile(HostileKind::kNan, "ROBOT_COMMAND", recent, rng);
    ASSERT_EQ(decode_message(nan.data(), nan.size(), c), DecodeStatus::kOk);
    bool has_nan = false;
    for (const double x : c.tau_ff) has_nan = has_nan || std::isnan(x);
    EXPECT_TRUE(has_nan);
  }
  for (const char* ch : {"ROBOT_STATE", "POLICY_SELECT", "SIM_CONTROL"}) {
    const std::deque<std::vector<uint8_t>> none;
    const auto bad = make_hostile(HostileKind::kBadLength, ch, none, rng);
    const auto forged = make_hostile(HostileKind::kForged, ch, none, rng);
    EXPECT_FALSE(bad.empty());
    EXPECT_GE(forged.size(), 8 + kAuthTrailerBytes) << ch;
  }
}

TEST(HostileTraffic, WithAKeyEveryKindFailsAuthentication) {
  std::array<uint8_t, kKeyBytes> key{};
  key.fill(3);
  MessageAuthenticator signer(key);
  const MessageAuthenticator receiver(key);
  const auto recent = recent_commands(&signer);
  ReplayGuard guard(1'000'000'000);
  AuthTrailer newest;  // the receiver has seen every real message
  for (const auto& b : recent) {
    ASSERT_EQ(receiver.check("ROBOT_COMMAND", b.data(), b.size(), newest), AuthVerdict::kAuthentic);
    ASSERT_EQ(guard.accept(newest, 1000), AuthVerdict::kAuthentic);
  }
  std::mt19937_64 rng(9);
  for (HostileKind k : all_hostile_kinds()) {
    for (int i = 0; i < 200; ++i) {
      const auto b = make_hostile(k, "ROBOT_COMMAND", recent, rng);
      AuthTrailer t;
      AuthVerdict v = AuthVerdict::kUnauthenticated;
      if (b.size() >= 8 && read_fingerprint(b.data(), b.size()) ==
                               static_cast<uint64_t>(joint_command_t::getHash())) {
        v = receiver.check("ROBOT_COMMAND", b.data(), b.size(), t);
        if (v == AuthVerdict::kAuthentic) v = guard.accept(t, 1000);
      }
      EXPECT_NE(v, AuthVerdict::kAuthentic) << to_string(k) << " #" << i;
    }
  }
}

TEST(HostileTraffic, SameSeedSameBytes) {
  const auto recent = recent_commands(nullptr);
  std::mt19937_64 a(77), b(77);
  for (HostileKind k : all_hostile_kinds()) {
    EXPECT_EQ(make_hostile(k, "ROBOT_COMMAND", recent, a),
              make_hostile(k, "ROBOT_COMMAND", recent, b));
  }
  EXPECT_THROW(hostile_kind_from_string("nonsense"), std::invalid_argument);
  EXPECT_EQ(hostile_kind_from_string("bit_flipped"), HostileKind::kBitFlipped);
}

}  // namespace
}  // namespace evoloco
