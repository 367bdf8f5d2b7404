#include "logger/message_ring.h"

#include <cstring>
#include <stdexcept>

namespace evoloco {

MessageRing::MessageRing(size_t slots, size_t slot_bytes) : slots_(slots) {
  if (slots == 0) throw std::invalid_argument("message ring needs at least one slot");
  for (auto& s : slots_) {
    s.data.reserve(slot_bytes);
    s.channel.reserve(64);  // LCM channel names have at most 63 characters
  }
}

bool MessageRing::try_push(const std::string& channel, std::span<const uint8_t> data,
                           int64_t recv_utime) {
  const uint64_t head = head_.load(std::memory_order_relaxed);
  const uint64_t tail = tail_.load(std::memory_order_acquire);
  if (head - tail >= slots_.size()) return false;
  Message& m = slots_[head % slots_.size()];
  m.channel.assign(channel);
  m.data.resize(data.size());
  if (!data.empty()) std::memcpy(m.data.data(), data.data(), data.size());
  m.recv_utime = recv_utime;
  head_.store(head + 1, std::memory_order_release);
  return true;
}

const MessageRing::Message* MessageRing::front() const {
  const uint64_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return nullptr;
  return &slots_[tail % slots_.size()];
}

void MessageRing::pop() {
  const uint64_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return;
  tail_.store(tail + 1, std::memory_order_release);
}

size_t MessageRing::size() const {
  return static_cast<size_t>(head_.load(std::memory_order_acquire) -
                             tail_.load(std::memory_order_acquire));
}

}  // namespace evoloco
