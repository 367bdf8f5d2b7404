#include "logger/message_types.h"

#include <gtest/gtest.h>

#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

using testing::encode;

TEST(MessageTypes, EveryEncodedSampleIsFoundByItsFingerprint) {
  const auto samples = testing::encoded_samples(testing::make_sample_messages(1));
  ASSERT_EQ(samples.size(), 9u);
  const std::vector<std::string> expected = {
      "robot_state_t",       "joint_command_t", "srbd_reference_t",
      "controller_status_t", "archive_t",       "evolver_progress_t",
      "policy_select_t",     "sim_control_t",   "run_info_t"};
  for (size_t i = 0; i < samples.size(); ++i) {
    const MessageType* t = find_message_type(samples[i].second);
    ASSERT_NE(t, nullptr) << samples[i].first;
    EXPECT_EQ(t->name, expected[i]);
    FlatMessage flat;
    EXPECT_TRUE(t->flatten(samples[i].second, flat)) << t->name;
  }
  EXPECT_EQ(message_types().size(), 10u);  // the nine above and archive_cell_t
}

TEST(MessageTypes, PeekHeaderReadsUtimeAndSeqWithoutDecoding) {
  const auto s = testing::make_sample_messages(2);
  const auto h = peek_header(encode(s.joint_command));
  ASSERT_TRUE(h);
  EXPECT_EQ(h->utime, s.joint_command.utime);
  EXPECT_EQ(h->seq, s.joint_command.seq);
  const auto a = peek_header(encode(s.archive));
  ASSERT_TRUE(a);
  EXPECT_EQ(a->seq, s.archive.seq);
}

TEST(MessageTypes, ForeignShortAndHeaderlessPayloadsHaveNoHeader) {
  std::vector<uint8_t> foreign(64, 0xab);
  EXPECT_EQ(find_message_type(foreign), nullptr);
  EXPECT_FALSE(peek_header(foreign));
  std::vector<uint8_t> short_payload = encode(testing::make_sample_messages(3).policy_select);
  short_payload.resize(20);
  EXPECT_NE(find_message_type(short_payload), nullptr);
  EXPECT_FALSE(peek_header(short_payload));
  archive_cell_t cell{};
  cell.num_params = 0;
  const auto cell_bytes = encode(cell);
  ASSERT_NE(find_message_type(cell_bytes), nullptr);
  EXPECT_FALSE(peek_header(cell_bytes));
}

TEST(MessageTypes, FlattenRejectsTruncatedAndPaddedPayloads) {
  auto bytes = encode(testing::make_sample_messages(4).robot_state);
  const MessageType* t = find_message_type(bytes);
  ASSERT_NE(t, nullptr);
  FlatMessage flat;
  auto cut = bytes;
  cut.resize(bytes.size() - 5);
  EXPECT_FALSE(t->flatten(cut, flat));
  auto padded = bytes;
  padded.push_back(0);
  EXPECT_FALSE(t->flatten(padded, flat));
}

TEST(MessageTypes, FlattenNamesArrayElementsByIndexAndRoundTripsDoubles) {
  const auto s = testing::make_sample_messages(5).robot_state;
  const auto bytes = encode(s);
  FlatMessage flat;
  ASSERT_TRUE(find_message_type(bytes)->flatten(bytes, flat));
  std::map<std::string, std::string> row(flat.row.begin(), flat.row.end());
  EXPECT_EQ(row.at("q[11]"), [&] {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", s.q[11]);
    return std::string(b);
  }());
  EXPECT_EQ(std::strtod(row.at("foot_force_world[3][2]").c_str(), nullptr),
            s.foot_force_world[3][2]);
  EXPECT_EQ(row.at("joint_names[0]"), "J0");
  EXPECT_EQ(row.at("foot_contact[2]"), std::to_string(s.foot_contact[2]));
  EXPECT_EQ(row.at("base_quat_world[3]").empty(), false);
  EXPECT_FALSE(row.count("q[12]"));
}

}  // namespace
}  // namespace evoloco
