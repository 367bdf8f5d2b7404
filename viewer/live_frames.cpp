#include "viewer/live_frames.h"

#include "viewer/frame_json.h"

namespace evoloco {

nlohmann::json LiveCounters::to_json() const {
  return {{"states", states},         {"lost", lost},
          {"frames", frames},         {"dropped", dropped},
          {"references", references}, {"statuses", statuses},
          {"archives", archives}};
}

LiveFrames::LiveFrames(nlohmann::json robot, double rate_hz)
    : robot_(std::move(robot)), rate_hz_(rate_hz) {}

void LiveFrames::on_state(const robot_state_t& s) {
  const std::lock_guard lock(mutex_);
  // A seq that goes back is a restarted robot process: not a gap.
  if (last_seq_ >= 0 && s.seq > last_seq_ + 1) counters_.lost += s.seq - last_seq_ - 1;
  last_seq_ = s.seq;
  state_ = s;  // copy assignment keeps the vectors' capacity
  have_state_ = new_state_ = true;
  ++counters_.states;
}

void LiveFrames::on_reference(const srbd_reference_t& r) {
  const std::lock_guard lock(mutex_);
  reference_ = r;
  have_reference_ = true;
  ++counters_.references;
}

void LiveFrames::on_status(const controller_status_t& s) {
  const std::lock_guard lock(mutex_);
  status_ = s;
  have_status_ = true;
  ++counters_.statuses;
}

void LiveFrames::on_archive(const archive_t& a) {
  const std::lock_guard lock(mutex_);
  archive_ = a;
  ++counters_.archives;
}

std::optional<std::string> LiveFrames::take_frame() {
  robot_state_t state;
  std::optional<srbd_reference_t> reference;
  std::optional<controller_status_t> status;
  LiveCounters counters;
  {
    const std::lock_guard lock(mutex_);
    if (!new_state_) return std::nullopt;
    new_state_ = false;
    state = state_;
    if (have_reference_) reference = reference_;
    if (have_status_) status = status_;
    ++counters_.frames;
    counters_.dropped += counters_.states - states_at_last_frame_ - 1;
    states_at_last_frame_ = counters_.states;
    counters = counters_;
  }
  FrameBuilder builder;
  if (reference) builder.on_reference(*reference);
  if (status) builder.on_status(*status);
  const nlohmann::json msg{
      {"type", "frame"}, {"frame", builder.frame(state)}, {"stats", counters.to_json()}};
  return msg.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::optional<std::string> LiveFrames::take_archive() {
  std::optional<archive_t> a;
  {
    const std::lock_guard lock(mutex_);
    if (!archive_ || archive_->archive_id == archive_id_sent_) return std::nullopt;
    a = std::move(archive_);
    archive_.reset();
    archive_id_sent_ = a->archive_id;
  }
  archive_json_ = archive_json(*a);
  const nlohmann::json msg{{"type", "archive"}, {"archive", archive_json_}};
  return msg.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

nlohmann::json LiveFrames::page_config() const {
  return {{"mode", "live"},  {"title", "evoloco viewer (live)"},
          {"source", "bus"}, {"rate_hz", rate_hz_},
          {"robot", robot_}, {"archive", archive_json_}};
}

std::string LiveFrames::hello() const {
  const nlohmann::json msg{{"type", "hello"}, {"config", page_config()}};
  return msg.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

LiveCounters LiveFrames::counters() const {
  const std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace evoloco
