#pragma once
// The recording pipeline of evoloco-logger. The LCM receive thread only filters, counts and
// copies each message into a preallocated ring (ingest()); a writer thread drains the ring into
// a LogWriter and flushes every flush_ms. When the ring is full the message is dropped and
// counted, so a slow disk never stalls the bus or its publishers.
//
//   Recorder rec(options, make_run_info("evoloco-logger", argc, argv));
//   rec.start(lcm);          // subscribes to every channel, starts both threads
//   ...                      // until SIGINT/SIGTERM
//   rec.stop();              // drains, flushes, closes
//   rec.stats().print(stdout);
#include <lcm/lcm-cpp.hpp>

#include <evoloco/run_info_t.hpp>

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>

#include "logger/channel_filter.h"
#include "logger/channel_stats.h"
#include "logger/log_writer.h"
#include "logger/message_ring.h"

namespace evoloco {

struct RecorderOptions {
  ChannelFilter filter;
  size_t ring_slots = 4096;
  size_t slot_bytes = 4096;
  int flush_ms = 100;
  LogWriterOptions writer;
};

class Recorder {
 public:
  /// Opens the first log file (writes the run info). Throws on a bad output path.
  Recorder(RecorderOptions options, run_info_t run_info);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Subscribes to every channel of lcm and starts the receive and writer threads.
  void start(lcm::LCM& lcm);
  /// Starts only the writer thread (the caller feeds ingest() itself).
  void start_writer();
  /// Stops receiving, writes what is buffered, flushes and closes. Idempotent. A write failure
  /// does not throw: check error() afterwards.
  void stop();

  /// Receive side, one producer thread: filter, statistics, copy into the ring or drop.
  void ingest(const std::string& channel, std::span<const uint8_t> data, int64_t recv_utime);

  /// Statistics of every accepted channel (messages seen on the bus, bytes, seq gaps,
  /// dropped). Read them after stop(), or from the ingest thread.
  const ChannelStatsTable& stats() const { return stats_; }
  int64_t ignored_messages() const { return ignored_; }
  int64_t dropped() const { return dropped_.load(); }
  int64_t written() const { return written_.load(); }
  /// First writer failure (e.g. disk full), "" when none. Thread-safe.
  std::string error() const;
  const std::vector<std::filesystem::path>& files() const { return writer_.files(); }

 private:
  struct LcmHandler;
  void writer_loop();
  void write_one(const MessageRing::Message& m);

  RecorderOptions options_;
  run_info_t run_info_;
  LogWriter writer_;
  MessageRing ring_;
  ChannelStatsTable stats_;
  std::map<std::string, bool> accepted_;  ///< filter decision per channel, cached
  int64_t ignored_ = 0;
  std::atomic<int64_t> dropped_{0};
  std::atomic<int64_t> written_{0};
  std::string archive_id_;

  lcm::LCM* lcm_ = nullptr;
  lcm::Subscription* subscription_ = nullptr;
  std::unique_ptr<LcmHandler> handler_;
  std::thread receive_thread_;
  std::thread writer_thread_;
  std::atomic<bool> stop_receive_{false};
  std::atomic<bool> stop_writer_{false};
  bool stopped_ = false;
  mutable std::mutex error_mutex_;
  std::string error_;
};

}  // namespace evoloco
