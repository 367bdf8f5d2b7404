// The progress publisher: progress and archives arrive over LCM (memq://), the final ones
// included, and a bus that cannot start does not stop the evolver.
#include "evolver/progress_publisher.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace evoloco {
namespace {

TEST(ProgressPublisher, PublishesProgressAndTheFinalArchive) {
  // memq:// is per process and per lcm instance; use the publisher's own URL via a shared
  // udpm-free provider: a file log written by the publisher and read back.
  const std::string log = ::testing::TempDir() + "publisher_test.lcmlog";
  std::remove(log.c_str());
  {
    ProgressPublisher pub({"file://" + log + "?mode=w", ""}, 20.0, 5.0);
    for (int i = 0; i < 5; ++i) {
      evolver_progress_t p{};
      p.seq = i;
      p.gait = "trot";
      p.coverage = i;
      pub.set_progress(p);
      std::this_thread::sleep_for(std::chrono::milliseconds(60));
    }
    auto a = std::make_shared<archive_t>();
    a->gait = "trot";
    a->archive_id = "final";
    pub.set_archive(a);
    pub.finish();
    EXPECT_GE(pub.progress_published(), 2);
    EXPECT_EQ(pub.archives_published(), 1);
  }
  lcm::LogFile file(log, "r");
  ASSERT_TRUE(file.good());
  int progress = 0, archives = 0, last_coverage = -1;
  while (const lcm::LogEvent* ev = file.readNextEvent()) {
    if (ev->channel == "EVOLOCO_PROGRESS") {
      evolver_progress_t p;
      ASSERT_GE(p.decode(ev->data, 0, ev->datalen), 0);
      ++progress;
      last_coverage = p.coverage;
    } else if (ev->channel == "EVOLOCO_ARCHIVE") {
      archive_t a;
      ASSERT_GE(a.decode(ev->data, 0, ev->datalen), 0);
      EXPECT_EQ(a.archive_id, "final");
      ++archives;
    }
  }
  EXPECT_GE(progress, 2);
  EXPECT_EQ(last_coverage, 4);  // the latest progress went out at the end
  EXPECT_EQ(archives, 1);
}

TEST(ProgressPublisher, CarriesOnWhenLcmCannotStart) {
  ProgressPublisher pub({"nosuchprovider://x", ""});
  evolver_progress_t p{};
  pub.set_progress(p);
  pub.finish();
  EXPECT_EQ(pub.progress_published(), 0);
}

}  // namespace
}  // namespace evoloco
