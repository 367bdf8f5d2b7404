// Two real processes exchange messages over udpm multicast inside a private network namespace.
#include <gtest/gtest.h>
#include <evoloco/policy_select_t.hpp>

#include <set>

#include "core/transport/lcm_bus.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using namespace std::chrono_literals;
using testing::Subprocess;

TEST(LcmTwoProcess, EveryPingIsAnsweredByTheOtherProcess) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  const std::string url = "udpm://239.255.76.67:7667?ttl=0";
  LcmBus bus({url, "_twoproc"});
  std::set<int64_t> answered;
  auto sub = bus.subscribe<policy_select_t>(
      "PONG", [&](const policy_select_t& m, int64_t) { answered.insert(m.seq); });
  Subprocess peer({testing::bin_path("lcm_echo_peer").string(), "--lcm.url", url,
                   "--lcm.channel_suffix", "_twoproc"});

  // Handshake: the peer needs a moment to subscribe; ping until it answers.
  policy_select_t ping{};
  ping.seq = -1;
  const bool up = testing::eventually(
      [&] {
        bus.publish("PING", ping);
        bus.handle_timeout_ms(20);
        return answered.count(-1) > 0;
      },
      10s);
  ASSERT_TRUE(up) << "the peer never answered";

  // Ping-pong: each message waits for its answer, as a lockstep controller would.
  constexpr int kCount = 200;
  for (int i = 0; i < kCount; ++i) {
    ping.seq = i;
    ping.utime = wall_utime();
    bus.publish("PING", ping);
    ASSERT_TRUE(testing::eventually(
        [&] {
          bus.handle_timeout_ms(5);
          return answered.count(i) > 0;
        },
        2s))
        << "no answer to message " << i;
  }
  EXPECT_EQ(static_cast<int>(answered.size()), kCount + 1);
  EXPECT_EQ(peer.stop(), 0);
}

TEST(LcmTwoProcess, BadUdpmUrlGivesAClearError) {
  // The URL is named in the error, so a user sees which setting is wrong.
  try {
    LcmBus bus({"udpm://239.255.76.67:99999", ""});
    FAIL() << "an invalid port started";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("99999"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evoloco
