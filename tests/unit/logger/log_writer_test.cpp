#include "logger/log_writer.h"

#include <gtest/gtest.h>

#include "logger/log_reader.h"
#include "logger/run_info.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

namespace fs = std::filesystem;

run_info_t test_run_info() {
  const char* argv[] = {"logger_test", "--out", "x"};
  run_info_t info = make_run_info("evoloco-logger", 3, argv);
  set_entry(info, "robot", "anymal");
  return info;
}

TEST(LogWriter, FirstEventIsTheRunInfoAndLcmLogFileReadsTheFile) {
  testing::ScratchDir dir("log_writer");
  LogWriterOptions o;
  o.dir = dir.path() / "sub";
  o.name = "run";
  {
    LogWriter w(o, test_run_info());
    const std::vector<uint8_t> data(100, 7);
    for (int i = 0; i < 10; ++i) w.write("ROBOT_STATE", data, 1000 + i);
    EXPECT_EQ(w.events_written(), 11);
  }
  const fs::path file = o.dir / "run-000.lcmlog";
  ASSERT_TRUE(fs::exists(file));
  lcm::LogFile log(file.string(), "r");
  ASSERT_TRUE(log.good());
  const lcm::LogEvent* ev = log.readNextEvent();
  ASSERT_NE(ev, nullptr);
  EXPECT_EQ(ev->channel, kRunInfoChannel);
  run_info_t info;
  ASSERT_EQ(info.decode(ev->data, 0, ev->datalen), ev->datalen);
  EXPECT_EQ(info.process, "evoloco-logger");
  EXPECT_EQ(entry(info, "robot"), "anymal");
  EXPECT_EQ(entry(info, "command_line"), "logger_test --out x");
  EXPECT_FALSE(entry(info, "hostname").empty());
  EXPECT_NE(info.version.find("git"), std::string::npos);
  int n = 0;
  while ((ev = log.readNextEvent())) {
    EXPECT_EQ(ev->channel, "ROBOT_STATE");
    EXPECT_EQ(ev->timestamp, 1000 + n);
    ++n;
  }
  EXPECT_EQ(n, 10);
}

TEST(LogWriter, RotatesIntoNumberedFilesEachStartingWithTheRunInfo) {
  testing::ScratchDir dir("log_writer");
  LogWriterOptions o;
  o.dir = dir.path();
  o.name = "rot";
  o.rotate_bytes = 5000;
  const std::vector<uint8_t> data(1000, 1);
  std::vector<fs::path> files;
  {
    LogWriter w(o, test_run_info());
    for (int i = 0; i < 20; ++i) w.write("BIG", data, i);
    files = w.files();
  }
  ASSERT_GE(files.size(), 4u);
  int total = 0;
  for (size_t i = 0; i < files.size(); ++i) {
    EXPECT_EQ(files[i], LogWriter::file_path(o, static_cast<int>(i)));
    EXPECT_LE(fs::file_size(files[i]), 5000u) << files[i];
    LogReader r(files[i]);
    auto first = r.next();
    ASSERT_TRUE(first);
    EXPECT_EQ(first->channel, kRunInfoChannel);
    while (auto ev = r.next()) {
      EXPECT_EQ(ev->channel, "BIG");
      EXPECT_EQ(ev->timestamp_us, total);
      ++total;
    }
    EXPECT_FALSE(r.error());
  }
  EXPECT_EQ(total, 20);
}

TEST(LogWriter, RefusesToOverwriteAnExistingLog) {
  testing::ScratchDir dir("log_writer");
  LogWriterOptions o;
  o.dir = dir.path();
  o.name = "same";
  { LogWriter w(o, test_run_info()); }
  try {
    LogWriter w(o, test_run_info());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("same-000.lcmlog' exists already"), std::string::npos);
  }
}

TEST(LogWriter, UpdatedRunInfoIsWrittenAtOnce) {
  testing::ScratchDir dir("log_writer");
  LogWriterOptions o;
  o.dir = dir.path();
  {
    LogWriter w(o, test_run_info());
    auto info = test_run_info();
    set_entry(info, "archive_id", "abc");
    w.update_run_info(info);
  }
  LogReader r(LogWriter::file_path(o, 0));
  r.next();
  auto second = r.next();
  ASSERT_TRUE(second);
  run_info_t info;
  ASSERT_GT(info.decode(second->data.data(), 0, static_cast<int>(second->data.size())), 0);
  EXPECT_EQ(entry(info, "archive_id"), "abc");
  EXPECT_EQ(info.seq, 1);
}

}  // namespace
}  // namespace evoloco
