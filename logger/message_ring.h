#pragma once
// A bounded single-producer single-consumer queue of messages over preallocated slots, so the
// LCM receive thread never waits for the disk. The producer copies a message into a free slot
// or, when all slots are full, drops it (try_push returns false and the caller counts it).
// Slots keep their capacity: a message larger than the slot size grows that slot once, after
// which the ring allocates nothing.
//
//   MessageRing ring(4096, 2048);
//   ring.try_push("ROBOT_STATE", data, utime);           // LCM thread
//   while (const auto* m = ring.front()) { write(*m); ring.pop(); }   // writer thread
#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace evoloco {

class MessageRing {
 public:
  struct Message {
    std::string channel;
    std::vector<uint8_t> data;  ///< size = payload size; capacity preallocated
    int64_t recv_utime = 0;
  };

  MessageRing(size_t slots, size_t slot_bytes);

  /// Producer side. False when the ring is full (the message is not stored).
  bool try_push(const std::string& channel, std::span<const uint8_t> data, int64_t recv_utime);

  /// Consumer side: the oldest message, nullptr when empty; pop() releases it.
  const Message* front() const;
  void pop();

  size_t capacity() const { return slots_.size(); }
  size_t size() const;

 private:
  std::vector<Message> slots_;
  /// Monotonic counters; slot = counter % capacity. Each on its own cache line.
  alignas(64) std::atomic<uint64_t> head_{0};  ///< next slot to fill (producer)
  alignas(64) std::atomic<uint64_t> tail_{0};  ///< next slot to read (consumer)
};

}  // namespace evoloco
