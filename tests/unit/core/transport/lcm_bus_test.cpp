#include "core/transport/lcm_bus.h"

#include <gtest/gtest.h>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>

namespace evoloco {
namespace {

TEST(LcmBus, TypedPublishSubscribeOverMemq) {
  LcmBus bus({"memq://", ""});
  std::vector<int64_t> got;
  auto sub = bus.subscribe<policy_select_t>(
      "POLICY_SELECT", [&](const policy_select_t& m, int64_t) { got.push_back(m.seq); });
  for (int i = 0; i < 5; ++i) {
    policy_select_t m{};
    m.seq = i;
    bus.publish("POLICY_SELECT", m);
  }
  while (bus.handle_timeout_ms(0) > 0) {
  }
  EXPECT_EQ(got, (std::vector<int64_t>{0, 1, 2, 3, 4}));
}

TEST(LcmBus, SuffixIsAppendedToEveryChannel) {
  LcmBus a({"memq://", "_stack2"});
  EXPECT_EQ(a.channel("ROBOT_STATE"), "ROBOT_STATE_stack2");
  int on_plain = 0, on_suffixed = 0;
  auto s1 = a.subscribe_raw("ROBOT_STATE", [&](const lcm::ReceiveBuffer&) { ++on_suffixed; });
  auto s2 = a.subscribe_raw(
      "ROBOT_STATE", [&](const lcm::ReceiveBuffer&) { ++on_plain; },
      /*regex=*/true);  // regex: the literal name, no suffix
  a.publish("ROBOT_STATE", robot_state_t{});
  while (a.handle_timeout_ms(0) > 0) {
  }
  EXPECT_EQ(on_suffixed, 1);
  EXPECT_EQ(on_plain, 0);
  EXPECT_THROW(a.channel(std::string(60, 'X')), TransportError);
}

TEST(LcmBus, UndecodableMessagesAreCountedNotDelivered) {
  LcmBus bus({"memq://", ""});
  int delivered = 0;
  auto sub = bus.subscribe<robot_state_t>("ROBOT_STATE",
                                          [&](const robot_state_t&, int64_t) { ++delivered; });
  const uint8_t junk[5] = {1, 2, 3, 4, 5};
  bus.publish_raw("ROBOT_STATE", junk, sizeof junk);
  bus.publish("ROBOT_STATE", policy_select_t{});  // foreign type on the channel
  while (bus.handle_timeout_ms(0) > 0) {
  }
  EXPECT_EQ(delivered, 0);
  EXPECT_EQ(bus.decode_errors(), 2);
}

TEST(LcmBus, UnsubscribesWhenTheSubscriptionDies) {
  LcmBus bus({"memq://", ""});
  int n = 0;
  {
    auto sub = bus.subscribe<policy_select_t>("X", [&](const policy_select_t&, int64_t) { ++n; });
    LcmBus::Subscription moved = std::move(sub);  // the moved-from one must not unsubscribe
    bus.publish("X", policy_select_t{});
    while (bus.handle_timeout_ms(0) > 0) {
    }
  }
  bus.publish("X", policy_select_t{});
  while (bus.handle_timeout_ms(0) > 0) {
  }
  EXPECT_EQ(n, 1);
}

TEST(LcmBus, BadUrlGivesAClearError) {
  try {
    LcmBus bus({"nosuchprovider://x", ""});
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("nosuchprovider://x"), std::string::npos);
  }
}

}  // namespace
}  // namespace evoloco
