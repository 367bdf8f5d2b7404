#include "logger/log_reader.h"

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <filesystem>
#include <fstream>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

namespace fs = std::filesystem;

// Writes n events with lcm::LogFile (the reference writer); returns the event sizes.
std::vector<int64_t> write_reference_log(const fs::path& path, int n) {
  lcm::LogFile log(path.string(), "w");
  std::vector<int64_t> sizes;
  for (int i = 0; i < n; ++i) {
    std::vector<uint8_t> data(static_cast<size_t>(10 + i), static_cast<uint8_t>(i));
    lcm::LogEvent ev;
    ev.eventnum = i;
    ev.timestamp = 1000 + i;
    ev.channel = "CH" + std::to_string(i % 3);
    ev.datalen = static_cast<int32_t>(data.size());
    ev.data = data.data();
    EXPECT_EQ(log.writeEvent(&ev), 0);
    sizes.push_back(28 + static_cast<int64_t>(ev.channel.size() + data.size()));
  }
  return sizes;
}

void truncate_to(const fs::path& path, int64_t size) {
  fs::resize_file(path, static_cast<uintmax_t>(size));
}

void poke(const fs::path& path, int64_t offset, uint8_t value) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(offset);
  f.put(static_cast<char>(value));
}

TEST(LogReader, ReadsWhatLcmLogFileWrites) {
  testing::ScratchDir dir("log_reader");
  const fs::path path = dir.path() / "a.lcmlog";
  write_reference_log(path, 5);
  LogReader r(path);
  int n = 0;
  while (auto ev = r.next()) {
    EXPECT_EQ(ev->timestamp_us, 1000 + n);
    EXPECT_EQ(ev->channel, "CH" + std::to_string(n % 3));
    ASSERT_EQ(ev->data.size(), static_cast<size_t>(10 + n));
    EXPECT_EQ(ev->data[0], n);
    ++n;
  }
  EXPECT_EQ(n, 5);
  EXPECT_FALSE(r.error());
  EXPECT_EQ(r.valid_bytes(), r.file_size());
}

TEST(LogReader, TruncatedAnywhereKeepsTheCompleteEventsAndNamesTheOffset) {
  testing::ScratchDir dir("log_reader");
  const fs::path ref = dir.path() / "ref.lcmlog";
  const auto sizes = write_reference_log(ref, 4);
  const int64_t total = static_cast<int64_t>(fs::file_size(ref));
  for (int64_t cut = 1; cut < total; ++cut) {
    const fs::path p = dir.path() / "cut.lcmlog";
    fs::copy_file(ref, p, fs::copy_options::overwrite_existing);
    truncate_to(p, cut);
    int complete = 0;
    int64_t end = 0;
    while (complete < 4 && end + sizes[static_cast<size_t>(complete)] <= cut)
      end += sizes[static_cast<size_t>(complete++)];
    LogReader r(p);
    int n = 0;
    while (r.next()) ++n;
    ASSERT_EQ(n, complete) << "cut at " << cut;
    if (end == cut) {
      EXPECT_FALSE(r.error()) << "cut at an event boundary " << cut;
    } else {
      ASSERT_TRUE(r.error()) << "cut at " << cut;
      EXPECT_NE(
          r.error()->find(p.string() + ": byte offset " + std::to_string(end) + ": truncated"),
          std::string::npos)
          << *r.error();
    }
    EXPECT_EQ(r.valid_bytes(), end);
  }
}

TEST(LogReader, CorruptSyncOrLengthStopsWithAClearError) {
  testing::ScratchDir dir("log_reader");
  const fs::path p = dir.path() / "bad.lcmlog";
  const auto sizes = write_reference_log(p, 3);
  poke(p, sizes[0] + 1, 0x00);  // second event's sync word
  {
    LogReader r(p);
    EXPECT_TRUE(r.next());
    EXPECT_FALSE(r.next());
    ASSERT_TRUE(r.error());
    EXPECT_NE(r.error()->find("byte offset " + std::to_string(sizes[0]) + ": bad sync word"),
              std::string::npos)
        << *r.error();
  }
  write_reference_log(p, 3);
  poke(p, 20, 0x7f);  // first event's channel length: huge
  {
    LogReader r(p);
    EXPECT_FALSE(r.next());
    ASSERT_TRUE(r.error());
    EXPECT_NE(r.error()->find("byte offset 0: corrupt event header: channel length"),
              std::string::npos)
        << *r.error();
  }
  write_reference_log(p, 3);
  poke(p, 24, 0x7f);  // data length beyond the file
  {
    LogReader r(p);
    EXPECT_FALSE(r.next());
    ASSERT_TRUE(r.error());
    EXPECT_NE(r.error()->find("byte offset 0: truncated event"), std::string::npos) << *r.error();
  }
}

TEST(LogReader, MissingFileIsNamed) {
  try {
    LogReader r("/nonexistent/x.lcmlog");
    FAIL();
  } catch (const LogError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.lcmlog"), std::string::npos);
  }
}

}  // namespace
}  // namespace evoloco
