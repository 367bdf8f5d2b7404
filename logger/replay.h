#pragma once
// Plays a log onto the bus: every accepted event is published on its channel (plus the bus's
// channel suffix) with the original spacing divided by speed; speed 0 plays as fast as possible.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core/transport/lcm_bus.h"
#include "logger/channel_filter.h"

namespace evoloco {

struct ReplayOptions {
  double speed = 1.0;  ///< 1 = real time, 2 = twice as fast, 0 = no waiting
  ChannelFilter filter;
};

struct ReplayResult {
  int64_t published = 0;
  int64_t skipped = 0;               ///< events the filter rejected
  std::optional<std::string> error;  ///< truncated or corrupt log: where playing stopped
};

/// Plays until the end of the log, the first bad event, or *stop becoming true.
ReplayResult replay_log(const std::filesystem::path& log, LcmBus& bus, const ReplayOptions& options,
                        const std::atomic<bool>* stop = nullptr);

}  // namespace evoloco
