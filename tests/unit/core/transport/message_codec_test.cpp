// decode_message: the datagrams that killed processes (issue 12) are refused by kind, without
// throwing or allocating what a length field asks for; everything valid decodes and re-encodes
// to the same bytes.
#include "core/transport/message_codec.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

using testing::encode;

void put_i32(std::vector<uint8_t>& b, size_t at, int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(u >> (24 - 8 * i));
}

// Offset of joint_command_t.num_joints: fingerprint, utime, seq, state_seq, mode.
constexpr size_t kNumJointsAt = 8 + 8 + 8 + 8 + 1;

template <class Msg>
void expect_valid_and_prefixes_truncated(const Msg& m) {
  const auto bytes = encode(m);
  Msg back;
  ASSERT_EQ(decode_message(bytes.data(), bytes.size(), back), DecodeStatus::kOk);
  EXPECT_EQ(encode(back), bytes);
  for (size_t cut = 0; cut < bytes.size(); ++cut) {
    Msg t;
    ASSERT_EQ(decode_message(bytes.data(), cut, t), DecodeStatus::kTruncated) << "cut " << cut;
  }
  std::vector<uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_EQ(decode_message(longer.data(), longer.size(), back), DecodeStatus::kTrailingBytes);
}

TEST(MessageCodec, EveryTypeDecodesAndEveryPrefixIsTruncated) {
  const auto s = testing::make_sample_messages(7);
  expect_valid_and_prefixes_truncated(s.robot_state);
  expect_valid_and_prefixes_truncated(s.joint_command);
  expect_valid_and_prefixes_truncated(s.srbd_reference);
  expect_valid_and_prefixes_truncated(s.controller_status);
  expect_valid_and_prefixes_truncated(s.archive);
  expect_valid_and_prefixes_truncated(s.evolver_progress);
  expect_valid_and_prefixes_truncated(s.policy_select);
  expect_valid_and_prefixes_truncated(s.sim_control);
  expect_valid_and_prefixes_truncated(s.run_info);
}

TEST(MessageCodec, TheCraftedCommandsOfTheIssueAreBadLengths) {
  const auto s = testing::make_sample_messages(3);
  const std::vector<uint8_t> real = encode(s.joint_command);
  // num_joints = -1 and nothing after it: 37 bytes (lcm-gen threw std::length_error).
  std::vector<uint8_t> short_negative(real.begin(), real.begin() + kNumJointsAt + 4);
  put_i32(short_negative, kNumJointsAt, -1);
  ASSERT_EQ(short_negative.size(), 37u);
  joint_command_t c;
  std::string detail;
  EXPECT_EQ(decode_message(short_negative.data(), short_negative.size(), c, &detail),
            DecodeStatus::kBadLength);
  EXPECT_EQ(detail, "joint_command_t.num_joints = -1");
  // num_joints = 2^31 - 1 (lcm-gen asked for 16 GiB and its int byte count overflowed).
  std::vector<uint8_t> huge = real;
  put_i32(huge, kNumJointsAt, 0x7fffffff);
  EXPECT_EQ(decode_message(huge.data(), huge.size(), c), DecodeStatus::kBadLength);
  // A count within the maximum but beyond the bytes: truncated.
  std::vector<uint8_t> beyond = real;
  put_i32(beyond, kNumJointsAt, 64);
  EXPECT_EQ(decode_message(beyond.data(), beyond.size(), c), DecodeStatus::kTruncated);
}

TEST(MessageCodec, StringLengthsAreChecked) {
  robot_state_t m = testing::make_sample_messages(5).robot_state;
  m.joint_names[0] = "x";
  std::vector<uint8_t> b = encode(m);
  // joint_names[0] starts after fingerprint, utime, seq, last_command_seq, num_joints.
  const size_t at = 8 + 8 + 8 + 8 + 4;
  robot_state_t out;
  put_i32(b, at, 0);  // lcm-gen's assign(length - 1) threw on this
  EXPECT_EQ(decode_message(b.data(), b.size(), out), DecodeStatus::kBadLength);
  put_i32(b, at, -7);
  EXPECT_EQ(decode_message(b.data(), b.size(), out), DecodeStatus::kBadLength);
  put_i32(b, at, 2);
  b[at + 4 + 1] = 'y';  // no NUL where the string ends
  EXPECT_EQ(decode_message(b.data(), b.size(), out), DecodeStatus::kBadLength);
}

TEST(MessageCodec, ForeignBytesAreForeign) {
  const auto s = testing::make_sample_messages(1);
  const auto state = encode(s.robot_state);
  joint_command_t c;
  EXPECT_EQ(decode_message(state.data(), state.size(), c), DecodeStatus::kForeignFingerprint);
  std::vector<uint8_t> random(300);
  std::mt19937_64 rng(11);
  for (auto& x : random) x = static_cast<uint8_t>(rng());
  EXPECT_EQ(decode_message(random.data(), random.size(), c), DecodeStatus::kForeignFingerprint);
}

// Bit flips anywhere in real messages: never a throw or a crash; whatever decodes re-encodes to
// exactly the bytes given.
template <class Msg>
void flip_bits(const Msg& m, std::mt19937_64& rng, DecodeCounts& counts) {
  const auto bytes = encode(m);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<uint8_t> b = bytes;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f) b[rng() % b.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
    Msg out;
    const DecodeStatus st = decode_message(b.data(), b.size(), out);
    ++counts[st];
    if (st == DecodeStatus::kOk) {
      ASSERT_EQ(encode(out), b);
    }
  }
}

TEST(MessageCodec, BitFlipsNeverThrowAndWhatDecodesIsExact) {
  const auto s = testing::make_sample_messages(9);
  std::mt19937_64 rng(2026);
  DecodeCounts counts;
  flip_bits(s.robot_state, rng, counts);
  flip_bits(s.joint_command, rng, counts);
  flip_bits(s.archive, rng, counts);
  flip_bits(s.run_info, rng, counts);
  flip_bits(s.sim_control, rng, counts);
  // Flips in lengths, strings and fingerprints were refused; flips in values decoded.
  EXPECT_GT(counts[DecodeStatus::kOk], 0);
  EXPECT_GT(counts[DecodeStatus::kForeignFingerprint], 0);
  EXPECT_GT(counts[DecodeStatus::kBadLength] + counts[DecodeStatus::kTruncated], 0);
  std::printf("bit flips: ok %lld, dropped: %s\n",
              static_cast<long long>(counts[DecodeStatus::kOk]), counts.text().c_str());
}

TEST(MessageCodec, CountsText) {
  DecodeCounts c;
  EXPECT_EQ(c.text(), "none");
  ++c[DecodeStatus::kTruncated];
  ++c[DecodeStatus::kBadLength];
  ++c[DecodeStatus::kBadLength];
  ++c[DecodeStatus::kOk];
  EXPECT_EQ(c.dropped(), 3);
  EXPECT_EQ(c.text(), "truncated 1, bad_length 2");
}

}  // namespace
}  // namespace evoloco
