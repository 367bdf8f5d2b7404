#pragma once
// Publishes EVOLOCO_PROGRESS (a few Hz) and EVOLOCO_ARCHIVE (on change, at most 1 Hz, and at
// the end) from its own thread, so LCM never slows the evaluation: the evolver only hands over
// the latest snapshot under a mutex. When LCM cannot start, it says so once and the evolver
// carries on without publishing.
#include <evoloco/archive_t.hpp>
#include <evoloco/evolver_progress_t.hpp>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "core/transport/lcm_bus.h"

namespace evoloco {

class ProgressPublisher {
 public:
  ProgressPublisher(const BusOptions& bus, double progress_hz = 4.0, double archive_hz = 1.0);
  ~ProgressPublisher();  ///< finish()es
  ProgressPublisher(const ProgressPublisher&) = delete;
  ProgressPublisher& operator=(const ProgressPublisher&) = delete;

  void set_progress(const evolver_progress_t& progress);
  void set_archive(std::shared_ptr<const archive_t> archive);
  /// Publishes the latest progress and archive once more and stops the thread.
  void finish();

  int64_t progress_published() const;
  int64_t archives_published() const;

 private:
  void loop(BusOptions bus);

  double progress_period_s_, archive_period_s_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  evolver_progress_t progress_{};
  bool progress_new_ = false;
  std::shared_ptr<const archive_t> archive_;
  bool archive_new_ = false;
  int64_t progress_count_ = 0, archive_count_ = 0;
  std::thread thread_;
};

}  // namespace evoloco
