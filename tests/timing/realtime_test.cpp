#include "core/timing/realtime.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <thread>

namespace evoloco {
namespace {

TEST(Realtime, NothingRequestedChangesNothingAndSaysSo) {
  const RealtimeReport r = apply_realtime({});
  EXPECT_FALSE(r.fifo.requested || r.memory.requested || r.affinity.requested);
  EXPECT_TRUE(r.all_applied());
  EXPECT_NE(r.summary().find("SCHED_FIFO not requested"), std::string::npos) << r.summary();
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
}

// In a thread of its own: on Linux scheduling and affinity are per thread, so the test process
// keeps its settings.
TEST(Realtime, PinsToAnExistingCpuAndExplainsAMissingOne) {
  std::thread([] {
    const RealtimeReport ok = apply_realtime({.cpu = 0});
    EXPECT_TRUE(ok.affinity.applied) << ok.affinity.text;
    EXPECT_EQ(sched_getcpu(), 0);
    const int cpus = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
    const RealtimeReport bad = apply_realtime({.cpu = cpus + 7});
    EXPECT_TRUE(bad.affinity.requested);
    EXPECT_FALSE(bad.affinity.applied);
    EXPECT_FALSE(bad.all_applied());
    EXPECT_NE(bad.affinity.text.find("online CPUs"), std::string::npos) << bad.affinity.text;
  }).join();
}

TEST(Realtime, FifoIsAppliedWhenPermittedOrTheReasonIsGiven) {
  std::thread([] {
    const RealtimeReport r = apply_realtime({.fifo_priority = 10});
    if (r.fifo.applied) {
      EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
      EXPECT_EQ(r.fifo.text, "SCHED_FIFO 10 applied");
    } else {
      EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
      EXPECT_NE(r.fifo.text.find("not applied: "), std::string::npos) << r.fifo.text;
      EXPECT_NE(geteuid(), 0u) << "root was refused SCHED_FIFO: " << r.fifo.text;
    }
  }).join();
}

}  // namespace
}  // namespace evoloco
