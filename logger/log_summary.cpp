#include "logger/log_summary.h"

#include "core/transport/message_codec.h"

#include "logger/log_reader.h"
#include "logger/run_info.h"

namespace evoloco {

namespace {

void add_file(const std::filesystem::path& log, LogSummary& s) {
  LogReader reader(log);
  while (auto ev = reader.next()) {
    ++s.events;
    s.channels.add(ev->channel, ev->data, ev->timestamp_us);
    if (!s.run_info && ev->channel == kRunInfoChannel) {
      run_info_t info;
      if (evoloco::decode_message(ev->data.data(), ev->data.size(), info) ==
          evoloco::DecodeStatus::kOk) {
        s.run_info = std::move(info);
      }
    }
  }
  s.valid_bytes += reader.valid_bytes();
  s.file_size += reader.file_size();
  if (reader.error()) s.error = s.error ? *s.error + "; " + *reader.error() : *reader.error();
}

}  // namespace

LogSummary summarize_log(const std::filesystem::path& log) {
  return summarize_logs({log});
}

LogSummary summarize_logs(const std::vector<std::filesystem::path>& logs) {
  LogSummary s;
  s.files = static_cast<int>(logs.size());
  if (!logs.empty()) s.path = logs.front();
  for (const auto& log : logs) add_file(log, s);
  return s;
}

void LogSummary::print(std::FILE* out) const {
  if (files == 1) {
    std::fprintf(out, "log %s: %lld events, %lld bytes\n", path.c_str(),
                 static_cast<long long>(events), static_cast<long long>(file_size));
  } else {
    std::fprintf(out, "log set of %d files from %s: %lld events, %lld bytes\n", files, path.c_str(),
                 static_cast<long long>(events), static_cast<long long>(file_size));
  }
  if (run_info) {
    std::fprintf(out, "run: %s %s", run_info->process.c_str(), run_info->version.c_str());
    for (const char* key : {"hostname", "robot", "archive_id"}) {
      const std::string v = entry(*run_info, key);
      if (!v.empty()) std::fprintf(out, ", %s %s", key, v.c_str());
    }
    std::fprintf(out, "\n");
  } else {
    std::fprintf(out, "run: no %s event\n", kRunInfoChannel);
  }
  channels.print(out);
  if (error) {
    std::fprintf(out, "error: %s (statistics cover the %lld valid bytes before it)\n",
                 error->c_str(), static_cast<long long>(valid_bytes));
  }
}

}  // namespace evoloco
