#include "logger/replay.h"

#include <chrono>
#include <thread>

#include "logger/log_reader.h"

namespace evoloco {

ReplayResult replay_log(const std::filesystem::path& log, LcmBus& bus, const ReplayOptions& options,
                        const std::atomic<bool>* stop) {
  using Clock = std::chrono::steady_clock;
  LogReader reader(log);
  ReplayResult result;
  std::optional<int64_t> first_us;
  Clock::time_point start;
  while (auto ev = reader.next()) {
    if (stop && stop->load()) break;
    if (!options.filter.accepts(ev->channel)) {
      ++result.skipped;
      continue;
    }
    if (options.speed > 0) {
      if (!first_us) {
        first_us = ev->timestamp_us;
        start = Clock::now();
      }
      const double wait_us = static_cast<double>(ev->timestamp_us - *first_us) / options.speed;
      std::this_thread::sleep_until(start +
                                    std::chrono::microseconds(static_cast<int64_t>(wait_us)));
    }
    bus.publish_raw(ev->channel, ev->data.data(), ev->data.size());
    ++result.published;
  }
  result.error = reader.error();
  return result;
}

}  // namespace evoloco
