#include "core/transport/message_codec.h"

namespace evoloco {

uint64_t read_fingerprint(const void* data, size_t size) noexcept {
  if (size < 8) return 0;
  const auto* b = static_cast<const uint8_t*>(data);
  uint64_t fp = 0;
  for (int i = 0; i < 8; ++i) fp = (fp << 8) | b[i];
  return fp;
}

int64_t DecodeCounts::dropped() const {
  int64_t n = 0;
  for (size_t i = 1; i < by_status.size(); ++i) n += by_status[i];
  return n;
}

std::string DecodeCounts::text() const {
  std::string out;
  for (size_t i = 1; i < by_status.size(); ++i) {
    if (by_status[i] == 0) continue;
    if (!out.empty()) out += ", ";
    out += to_string(static_cast<DecodeStatus>(i));
    out += ' ';
    out += std::to_string(by_status[i]);
  }
  return out.empty() ? "none" : out;
}

}  // namespace evoloco
