#pragma once
// The live viewer's hand-over between the bus and the page. The LCM thread only copies the
// newest message of each kind into a slot (a copy into kept capacity: no allocation after the
// first message, no JSON, no I/O), so the viewer never holds the bus up; the server thread
// takes the newest state at the display rate and drops, and counts, the states in between.
//
//   LiveFrames live(robot_json(model));
//   bus.subscribe<robot_state_t>("ROBOT_STATE", [&](auto& s, int64_t) { live.on_state(s); });
//   if (auto frame = live.take_frame()) send_to_pages(*frame);   // at 30 Hz
#include <evoloco/archive_t.hpp>
#include <evoloco/controller_status_t.hpp>
#include <evoloco/robot_state_t.hpp>
#include <evoloco/srbd_reference_t.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

namespace evoloco {

struct LiveCounters {
  int64_t states = 0;      // robot states received
  int64_t lost = 0;        // states that never reached the viewer (gaps in their seq)
  int64_t frames = 0;      // states that became frames (sent to the pages)
  int64_t dropped = 0;     // states received but superseded before the next frame
  int64_t references = 0;  // SRBD references received
  int64_t statuses = 0;    // controller statuses received
  int64_t archives = 0;    // archives received
  nlohmann::json to_json() const;
};

class LiveFrames {
 public:
  /// robot: robot_json(); rate_hz: the display rate the pages are sent frames at.
  LiveFrames(nlohmann::json robot, double rate_hz);

  // Bus side (any thread).
  void on_state(const robot_state_t& s);
  void on_reference(const srbd_reference_t& r);
  void on_status(const controller_status_t& s);
  void on_archive(const archive_t& a);

  // Page side.
  /// {"type": "frame", "frame": {...frame_json...}, "stats": {...}} for the newest state, or
  /// nullopt when no state arrived since the last call.
  std::optional<std::string> take_frame();
  /// {"type": "archive", "archive": {...}} once per new archive (by id), else nullopt.
  std::optional<std::string> take_archive();
  /// The first message to a page: {"type": "hello", "config": {mode "live", robot, archive,
  /// rate_hz}}.
  std::string hello() const;
  /// The page's config (mode "live"), for build_page.
  nlohmann::json page_config() const;
  LiveCounters counters() const;

 private:
  const nlohmann::json robot_;
  const double rate_hz_;
  mutable std::mutex mutex_;
  robot_state_t state_;
  srbd_reference_t reference_;
  controller_status_t status_;
  bool have_state_ = false, new_state_ = false, have_reference_ = false, have_status_ = false;
  int64_t states_at_last_frame_ = 0;
  int64_t last_seq_ = -1;
  std::optional<archive_t> archive_;  // newest archive, not yet turned into JSON
  std::string archive_id_sent_;
  nlohmann::json archive_json_ = nullptr;  // the archive the pages have (server thread)
  LiveCounters counters_;
};

}  // namespace evoloco
