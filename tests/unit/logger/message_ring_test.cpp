#include "logger/message_ring.h"

#include <gtest/gtest.h>

#include <thread>

namespace evoloco {
namespace {

std::vector<uint8_t> bytes(size_t n, uint8_t v) {
  return std::vector<uint8_t>(n, v);
}

TEST(MessageRing, KeepsOrderAndRefusesWhenFull) {
  MessageRing ring(3, 16);
  EXPECT_TRUE(ring.try_push("A", bytes(4, 1), 10));
  EXPECT_TRUE(ring.try_push("B", bytes(5, 2), 20));
  EXPECT_TRUE(ring.try_push("C", bytes(6, 3), 30));
  EXPECT_FALSE(ring.try_push("D", bytes(7, 4), 40));
  EXPECT_EQ(ring.size(), 3u);
  const auto* m = ring.front();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->channel, "A");
  EXPECT_EQ(m->data, bytes(4, 1));
  EXPECT_EQ(m->recv_utime, 10);
  ring.pop();
  EXPECT_TRUE(ring.try_push("E", bytes(100, 5), 50));  // larger than a slot: the slot grows
  std::vector<std::string> order;
  while (const auto* x = ring.front()) {
    order.push_back(x->channel);
    if (x->channel == "E") {
      EXPECT_EQ(x->data, bytes(100, 5));
    }
    ring.pop();
  }
  EXPECT_EQ(order, (std::vector<std::string>{"B", "C", "E"}));
  EXPECT_EQ(ring.front(), nullptr);
}

TEST(MessageRing, ProducerAndConsumerThreadsLoseNothingAcceptedAndKeepOrder) {
  MessageRing ring(64, 32);
  constexpr int kMessages = 200000;
  int accepted = 0;
  std::vector<int64_t> seen;
  seen.reserve(kMessages);
  std::thread consumer([&] {
    int64_t last = -1;
    while (last != kMessages - 1) {
      if (const auto* m = ring.front()) {
        last = m->recv_utime;
        seen.push_back(last);
        ASSERT_EQ(m->data.size(), static_cast<size_t>(last % 32));
        ring.pop();
      }
    }
  });
  for (int i = 0; i < kMessages; ++i) {
    const auto payload = bytes(static_cast<size_t>(i % 32), static_cast<uint8_t>(i));
    bool pushed = ring.try_push("X", payload, i);
    // The last message must get through so the consumer ends.
    while (!pushed && i == kMessages - 1) pushed = ring.try_push("X", payload, i);
    accepted += pushed ? 1 : 0;
  }
  consumer.join();
  for (size_t k = 1; k < seen.size(); ++k) ASSERT_LT(seen[k - 1], seen[k]);
  EXPECT_EQ(seen.back(), kMessages - 1);
  EXPECT_EQ(static_cast<int>(seen.size()), accepted);
}

}  // namespace
}  // namespace evoloco
