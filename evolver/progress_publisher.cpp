#include "evolver/progress_publisher.h"

#include <chrono>
#include <cstdio>
#include <optional>

namespace evoloco {

ProgressPublisher::ProgressPublisher(const BusOptions& bus, double progress_hz, double archive_hz)
    : progress_period_s_(1.0 / progress_hz), archive_period_s_(1.0 / archive_hz) {
  thread_ = std::thread([this, bus] { loop(bus); });
}

ProgressPublisher::~ProgressPublisher() {
  finish();
}

void ProgressPublisher::set_progress(const evolver_progress_t& p) {
  std::lock_guard lock(mutex_);
  progress_ = p;
  progress_new_ = true;
}

void ProgressPublisher::set_archive(std::shared_ptr<const archive_t> a) {
  std::lock_guard lock(mutex_);
  archive_ = std::move(a);
  archive_new_ = true;
}

void ProgressPublisher::finish() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

int64_t ProgressPublisher::progress_published() const {
  std::lock_guard lock(mutex_);
  return progress_count_;
}
int64_t ProgressPublisher::archives_published() const {
  std::lock_guard lock(mutex_);
  return archive_count_;
}

void ProgressPublisher::loop(BusOptions options) {
  std::unique_ptr<LcmBus> bus;
  try {
    bus = std::make_unique<LcmBus>(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evoloco-evolver: not publishing over LCM (%s); writing files only\n",
                 e.what());
    return;
  }
  using clock = std::chrono::steady_clock;
  auto last_archive = clock::now() - std::chrono::hours(1);
  bool failed = false;
  auto publish = [&](auto&& fn) {
    try {
      fn();
    } catch (const std::exception& e) {
      if (!failed) std::fprintf(stderr, "evoloco-evolver: LCM publish failed (%s)\n", e.what());
      failed = true;
    }
  };
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait_for(lock, std::chrono::duration<double>(progress_period_s_), [&] { return stop_; });
    const bool stopping = stop_;
    const auto now = clock::now();
    std::shared_ptr<const archive_t> archive;
    if (archive_new_ && archive_ &&
        (stopping ||
         std::chrono::duration<double>(now - last_archive).count() >= archive_period_s_)) {
      archive = archive_;
      archive_new_ = false;
      last_archive = now;
    }
    std::optional<evolver_progress_t> progress;
    if (progress_new_ || stopping) {
      progress = progress_;
      progress_new_ = false;
    }
    lock.unlock();  // publish without holding the evolver up
    if (progress) {
      publish([&] { bus->publish("EVOLOCO_PROGRESS", *progress); });
    }
    if (archive) publish([&] { bus->publish("EVOLOCO_ARCHIVE", *archive); });
    lock.lock();
    if (progress) ++progress_count_;
    if (archive) ++archive_count_;
    if (stopping) return;
  }
}

}  // namespace evoloco
