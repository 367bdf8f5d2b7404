#include "viewer/replay_page.h"

#include <fstream>

#include "core/archive/archive_file.h"
#include "core/transport/message_codec.h"
#include "logger/log_reader.h"
#include "viewer/frame_json.h"
#include "viewer/page_builder.h"
#include "viewer/robot_json.h"

namespace evoloco {

ReplayPageSummary read_replay(const std::filesystem::path& log, const RobotModel& robot,
                              const ReplayPageOptions& options) {
  ReplayPageSummary s;
  FrameSampler sampler(options.rate_hz);
  FrameBuilder builder;
  nlohmann::json frames = nlohmann::json::array();
  std::optional<robot_state_t> pending;  // the newest state not taken, to end on the last one
  std::optional<archive_t> logged_archive;

  LogReader reader(log);
  robot_state_t state;
  srbd_reference_t reference;
  controller_status_t status;
  while (const auto e = reader.next()) {
    const uint8_t* data = e->data.data();
    const size_t size = e->data.size();
    if (e->channel == options.state_channel) {
      if (decode_message(data, size, state) != DecodeStatus::kOk) {
        ++s.undecodable;
        continue;
      }
      ++s.states;
      if (sampler.take(state.utime * 1e-6)) {
        frames.push_back(builder.frame(state, /*status_on_change=*/true));
        pending.reset();
      } else {
        pending = state;
      }
    } else if (e->channel == options.reference_channel) {
      if (decode_message(data, size, reference) != DecodeStatus::kOk) {
        ++s.undecodable;
        continue;
      }
      ++s.references;
      builder.on_reference(reference);
    } else if (e->channel == options.status_channel) {
      if (decode_message(data, size, status) != DecodeStatus::kOk) {
        ++s.undecodable;
        continue;
      }
      ++s.statuses;
      builder.on_status(status);
    } else if (e->channel == options.archive_channel) {
      try {
        logged_archive = decode_archive(data, size, log.string() + ": " + e->channel);
      } catch (const ArchiveError&) {
        ++s.undecodable;
      }
    }
  }
  s.log_error = reader.error();
  if (pending) frames.push_back(builder.frame(*pending, true));  // the run's last state
  if (frames.empty()) {
    throw ReplayError(log.string() + ": no " + options.state_channel +
                      " message to replay (is it a log of a running robot?)");
  }
  s.frames = static_cast<long long>(frames.size());
  s.first_time_s = frames.front().at("t").get<double>();
  s.last_time_s = frames.back().at("t").get<double>();

  nlohmann::json archive = nullptr;
  if (!options.archive_file.empty()) {
    archive = archive_json(load_archive(options.archive_file));
    s.archive_source = "file " + options.archive_file.string();
  } else if (logged_archive) {
    archive = archive_json(*logged_archive);
    s.archive_source = "log";
  }
  if (!archive.is_null()) s.archive_cells = archive.at("filled").get<int>();

  s.data = {{"mode", "replay"},
            {"title",
             options.title.empty() ? "evoloco replay: " + log.filename().string() : options.title},
            {"source", log.filename().string()},
            {"rate_hz", options.rate_hz},
            {"robot", robot_json(robot)},
            {"archive", std::move(archive)},
            {"frames", std::move(frames)}};
  return s;
}

ReplayPageSummary write_replay_page(const std::filesystem::path& log, const RobotModel& robot,
                                    const std::filesystem::path& out,
                                    const ReplayPageOptions& options) {
  ReplayPageSummary s = read_replay(log, robot, options);
  const std::string page = build_page(s.data);
  auto tmp = out;
  tmp += ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw ReplayError(out.string() + ": cannot be written (" + tmp.string() + ")");
    f.write(page.data(), static_cast<std::streamsize>(page.size()));
    if (!f.flush()) throw ReplayError(out.string() + ": write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out, ec);
  if (ec) throw ReplayError(out.string() + ": cannot be renamed into place: " + ec.message());
  return s;
}

}  // namespace evoloco
