// The LCM relay over real udpm multicast (inside a private network namespace): two URLs, a
// publisher on one side and a listener on the other, the relay in between in this process.
#include "tools/faults/lcm_relay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <set>
#include <vector>

#include "core/timing/rate_loop.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

constexpr const char* kRobotUrl = "udpm://239.255.76.68:7668?ttl=0";
constexpr const char* kControlUrl = "udpm://239.255.76.69:7669?ttl=0";

struct Arrival {
  std::string channel;
  int32_t seq;
  int64_t ns;
};

// Publishes n numbered messages on `channel` from one side, 1 per ms, and collects what arrives
// on the other side while the relay runs.
std::vector<Arrival> relay_run(const RelayOptions& options, const std::string& channel,
                               bool to_robot, int n, int blackout_at = -1) {
  LcmRelay relay(options);
  lcm::LCM source(to_robot ? kControlUrl : kRobotUrl);
  lcm::LCM sink(to_robot ? kRobotUrl : kControlUrl);
  std::vector<Arrival> got;
  struct Ctx {
    std::vector<Arrival>* got;
  } ctx{&got};
  sink.subscribeFunction(
          ".*",
          +[](const lcm::ReceiveBuffer* rb, const std::string& ch, Ctx* c) {
            int32_t seq = -1;
            if (rb->data_size >= 4) std::memcpy(&seq, rb->data, 4);
            c->got->push_back({ch, seq, monotonic_ns()});
          },
          &ctx)
      ->setQueueCapacity(10000);
  std::vector<int64_t> sent_ns(n);
  for (int i = 0; i < n; ++i) {
    if (i == blackout_at) relay.start_blackout();
    int32_t payload[16] = {i};
    sent_ns[i] = monotonic_ns();
    source.publish(channel, payload, sizeof payload);
    const int64_t until = monotonic_ns() + 1'000'000;
    while (monotonic_ns() < until) {
      relay.spin(1);
      while (sink.handleTimeout(0) > 0) {
      }
    }
  }
  const int64_t until = monotonic_ns() + 300'000'000;  // let held messages out
  while (monotonic_ns() < until) {
    relay.spin(5);
    while (sink.handleTimeout(0) > 0) {
    }
  }
  std::erase_if(got, [&](const Arrival& a) { return a.channel != channel; });
  // Arrival time relative to the message's own publication.
  for (auto& a : got) a.ns -= (a.seq >= 0 && a.seq < n) ? sent_ns[a.seq] : 0;
  return got;
}

RelayOptions base_options() {
  RelayOptions o;
  o.robot_url = kRobotUrl;
  o.control_url = kControlUrl;
  return o;
}

TEST(LcmRelay, ForwardsEveryChannelBothWaysUnimpaired) {
  ASSERT_TRUE(testing::udpm_available());
  const auto up = relay_run(base_options(), "ROBOT_STATE", false, 200);
  EXPECT_EQ(up.size(), 200u);
  const auto other = relay_run(base_options(), "CONTROLLER_STATUS", false, 100);
  EXPECT_EQ(other.size(), 100u);
  const auto down = relay_run(base_options(), "ROBOT_COMMAND", true, 200);
  EXPECT_EQ(down.size(), 200u);
  for (size_t i = 0; i < down.size(); ++i) EXPECT_EQ(down[i].seq, static_cast<int32_t>(i));
}

TEST(LcmRelay, LossIsSeededAndOnlyOnImpairedChannels) {
  ASSERT_TRUE(testing::udpm_available());
  RelayOptions o = base_options();
  o.impairment.loss = 0.2;
  o.impairment.seed = 7;
  const auto a = relay_run(o, "ROBOT_STATE", false, 500);
  const auto b = relay_run(o, "ROBOT_STATE", false, 500);
  // About 20 % lost (binomial, 500 draws: 100 +- 9 sd; a wide band), the same ones both times.
  EXPECT_GT(a.size(), 340u);
  EXPECT_LT(a.size(), 460u);
  std::set<int32_t> sa, sb;
  for (const auto& x : a) sa.insert(x.seq);
  for (const auto& x : b) sb.insert(x.seq);
  EXPECT_EQ(sa, sb) << "same seed, same losses";
  o.impairment.seed = 8;
  const auto c = relay_run(o, "ROBOT_STATE", false, 500);
  std::set<int32_t> sc;
  for (const auto& x : c) sc.insert(x.seq);
  EXPECT_NE(sa, sc) << "another seed, other losses";
  // A channel that is not impaired loses nothing.
  EXPECT_EQ(relay_run(o, "SRBD_REFERENCE", false, 200).size(), 200u);
}

TEST(LcmRelay, DelaysDuplicatesAndReorders) {
  ASSERT_TRUE(testing::udpm_available());
  RelayOptions o = base_options();
  o.impairment.delay_ms = 5;
  const auto d = relay_run(o, "ROBOT_COMMAND", true, 100);
  ASSERT_EQ(d.size(), 100u);
  // Never earlier than the delay (a lower bound holds on any machine).
  for (const auto& x : d) EXPECT_GE(x.ns, 5'000'000) << "seq " << x.seq;

  o.impairment.delay_ms = 0;
  o.impairment.duplicate = 0.1;
  o.impairment.reorder = 0.1;
  o.impairment.reorder_ms = 4;
  const auto r = relay_run(o, "ROBOT_STATE", false, 400);
  std::set<int32_t> distinct;
  int out_of_order = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    distinct.insert(r[i].seq);
    if (i > 0 && r[i].seq < r[i - 1].seq) ++out_of_order;
  }
  EXPECT_EQ(distinct.size(), 400u) << "nothing lost";
  EXPECT_GT(r.size(), 400u + 15) << "about 40 duplicates";
  EXPECT_GT(out_of_order, 10) << "about 40 messages overtaken";
}

TEST(LcmRelay, BlackoutDropsEveryImpairedMessageForItsLength) {
  ASSERT_TRUE(testing::udpm_available());
  RelayOptions o = base_options();
  o.blackout_ms = 200;
  const auto r = relay_run(o, "ROBOT_STATE", false, 400, 100);
  std::set<int32_t> seen;
  for (const auto& x : r) seen.insert(x.seq);
  // One message per ms at most: the 200 ms from message 100 on drop at most 200 messages,
  // message 100 itself, and nothing before; message 399 leaves 299 ms or more later.
  EXPECT_FALSE(seen.count(100));
  EXPECT_LE(400u - seen.size(), 200u);
  for (int s = 0; s < 100; ++s) EXPECT_TRUE(seen.count(s)) << s;
  EXPECT_TRUE(seen.count(399));
}

TEST(LcmRelay, RejectsBadSettings) {
  RelayOptions o = base_options();
  o.impairment.loss = 1.5;
  EXPECT_THROW(LcmRelay{o}, std::invalid_argument);
  o = base_options();
  o.control_url = o.robot_url;
  EXPECT_THROW(LcmRelay{o}, std::invalid_argument);
  o = base_options();
  o.impairment.delay_ms = -1;
  EXPECT_THROW(LcmRelay{o}, std::invalid_argument);
}

}  // namespace
}  // namespace evoloco
