// Fuzz target: the LCM log reader (logger/log_reader.*) and the log summary over it
// (logger/log_summary.*: per-channel statistics, the run info event), what `evoloco-log stats`
// and every log tool run on a file. The input is the log file. Nothing may throw past them;
// events must tile the file from its start, and reading stops at valid_bytes.
#include <cstdint>

#include "fuzz_support.h"
#include "logger/log_reader.h"
#include "logger/log_summary.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = evoloco::fuzz::write_scratch("input.lcmlog", data, size);
  int64_t events = 0;
  {
    evoloco::LogReader reader(path);
    int64_t expect_offset = 0;
    while (auto ev = reader.next()) {
      EVOLOCO_FUZZ_CHECK(ev->offset == expect_offset, "event at %lld, expected %lld",
                         static_cast<long long>(ev->offset), static_cast<long long>(expect_offset));
      EVOLOCO_FUZZ_CHECK(!ev->channel.empty(), "empty channel");
      expect_offset = ev->offset + 28 + static_cast<int64_t>(ev->channel.size()) +
                      static_cast<int64_t>(ev->data.size());
      ++events;
    }
    EVOLOCO_FUZZ_CHECK(reader.valid_bytes() == expect_offset, "valid_bytes");
    EVOLOCO_FUZZ_CHECK(reader.valid_bytes() <= static_cast<int64_t>(size), "beyond the file");
    EVOLOCO_FUZZ_CHECK(reader.error().has_value() == (reader.valid_bytes() != int64_t(size)),
                       "a log is clean exactly when it is read to its end");
  }
  const evoloco::LogSummary s = evoloco::summarize_log(path);
  EVOLOCO_FUZZ_CHECK(s.events == events, "summary events %lld, reader %lld",
                     static_cast<long long>(s.events), static_cast<long long>(events));
  return 0;
}
