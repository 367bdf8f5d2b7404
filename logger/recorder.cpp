#include "logger/recorder.h"

#include "core/transport/message_codec.h"

#include <evoloco/archive_t.hpp>

#include <chrono>

#include "logger/message_types.h"
#include "logger/run_info.h"

namespace evoloco {

struct Recorder::LcmHandler {
  Recorder* recorder;
  void handle(const lcm::ReceiveBuffer* rb, const std::string& channel) {
    recorder->ingest(channel,
                     std::span<const uint8_t>(static_cast<const uint8_t*>(rb->data), rb->data_size),
                     rb->recv_utime);
  }
};

Recorder::Recorder(RecorderOptions options, run_info_t run_info)
    : options_(std::move(options)),
      run_info_(std::move(run_info)),
      writer_(options_.writer, run_info_),
      ring_(options_.ring_slots, options_.slot_bytes) {}

Recorder::~Recorder() {
  stop();
}

void Recorder::start(lcm::LCM& lcm) {
  lcm_ = &lcm;
  handler_ = std::make_unique<LcmHandler>(LcmHandler{this});
  subscription_ = lcm.subscribe(".*", &LcmHandler::handle, handler_.get());
  // LCM's own queue sits before ours; our handler is fast, this only absorbs bursts.
  subscription_->setQueueCapacity(1000);
  start_writer();
  receive_thread_ = std::thread([this] {
    while (!stop_receive_.load()) {
      if (lcm_->handleTimeout(50) < 0) {
        std::lock_guard lock(error_mutex_);
        if (error_.empty()) error_ = "LCM receive failed";
        break;
      }
    }
  });
}

void Recorder::start_writer() {
  writer_thread_ = std::thread([this] { writer_loop(); });
}

void Recorder::stop() {
  if (stopped_) return;
  stopped_ = true;
  stop_receive_.store(true);
  if (receive_thread_.joinable()) receive_thread_.join();
  if (subscription_) {
    lcm_->unsubscribe(subscription_);
    subscription_ = nullptr;
  }
  stop_writer_.store(true);
  if (writer_thread_.joinable()) {
    writer_thread_.join();
  } else {
    writer_loop();  // never started: write what ingest() buffered
  }
}

std::string Recorder::error() const {
  std::lock_guard lock(error_mutex_);
  return error_;
}

void Recorder::ingest(const std::string& channel, std::span<const uint8_t> data,
                      int64_t recv_utime) {
  auto it = accepted_.find(channel);
  if (it == accepted_.end())
    it = accepted_.emplace(channel, options_.filter.accepts(channel)).first;
  if (!it->second) {
    ++ignored_;
    return;
  }
  ChannelStats& s = stats_.add(channel, data, recv_utime);
  if (!ring_.try_push(channel, data, recv_utime)) {
    ++s.dropped;
    dropped_.fetch_add(1);
  }
}

void Recorder::write_one(const MessageRing::Message& m) {
  writer_.write(m.channel, m.data, m.recv_utime);
  written_.fetch_add(1);
  // The run info names the archive in use: re-emit it when an archive with a new id passes.
  const MessageType* t = find_message_type(m.data);
  if (t && t->fingerprint == archive_t::getHash()) {
    archive_t archive;
    if (evoloco::decode_message(m.data.data(), m.data.size(), archive) ==
            evoloco::DecodeStatus::kOk &&
        archive.archive_id != archive_id_) {
      archive_id_ = archive.archive_id;
      set_entry(run_info_, "archive_id", archive_id_);
      writer_.update_run_info(run_info_);
    }
  }
  // Other processes describe themselves on EVOLOCO_RUN_INFO at start: keep their descriptions
  // in ours, so every later file of a rotated set names them too.
  if (t && t->fingerprint == run_info_t::getHash()) {
    run_info_t other;
    if (evoloco::decode_message(m.data.data(), m.data.size(), other) ==
            evoloco::DecodeStatus::kOk &&
        merge_process_run_info(run_info_, other)) {
      writer_.update_run_info(run_info_);
    }
  }
}

void Recorder::writer_loop() {
  using Clock = std::chrono::steady_clock;
  auto last_flush = Clock::now();
  const auto flush_period = std::chrono::milliseconds(options_.flush_ms);
  bool failed = false;
  while (true) {
    const bool stopping = stop_writer_.load();
    try {
      while (const MessageRing::Message* m = ring_.front()) {
        if (!failed) write_one(*m);
        ring_.pop();
        if (Clock::now() - last_flush >= flush_period) break;  // keep flushing on time
      }
      if (!failed && (stopping || Clock::now() - last_flush >= flush_period)) {
        writer_.flush();
        last_flush = Clock::now();
      }
    } catch (const std::exception& e) {
      // Stop writing; the logger's main loop sees error() and ends the recording.
      std::lock_guard lock(error_mutex_);
      if (error_.empty()) error_ = e.what();
      failed = true;
    }
    if (stopping && ring_.size() == 0) break;
    if (ring_.size() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

}  // namespace evoloco
