#include "core/timing/realtime.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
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
    const RealtimeReport ok = apply_realtime({.cpu = 0, .all_threads = false});
    EXPECT_TRUE(ok.affinity.applied) << ok.affinity.text;
    EXPECT_EQ(sched_getcpu(), 0);
    const int cpus = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
    const RealtimeReport bad = apply_realtime({.cpu = cpus + 7, .all_threads = false});
    EXPECT_TRUE(bad.affinity.requested);
    EXPECT_FALSE(bad.affinity.applied);
    EXPECT_FALSE(bad.all_applied());
    EXPECT_NE(bad.affinity.text.find("online CPUs"), std::string::npos) << bad.affinity.text;
  }).join();
}

TEST(Realtime, FifoIsAppliedWhenPermittedOrTheReasonIsGiven) {
  std::thread([] {
    const RealtimeReport r = apply_realtime({.fifo_priority = 10, .all_threads = false});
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

// A thread that was already running (as LCM's receive thread, made at the first subscribe)
// gets the settings too. Run in a child process: the whole process is changed.
TEST(Realtime, ThreadsThatAlreadyRunGetTheSettingsToo) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::atomic<int> tid{0}, stop{0};
    std::thread other([&] {
      tid = static_cast<int>(gettid());
      while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    while (tid == 0) std::this_thread::yield();
    const RealtimeReport r = apply_realtime({.fifo_priority = 10, .cpu = 0});
    cpu_set_t set;
    CPU_ZERO(&set);
    const bool pinned =
        sched_getaffinity(tid, sizeof set, &set) == 0 && CPU_COUNT(&set) == 1 && CPU_ISSET(0, &set);
    // FIFO only where permitted (root in CI); the affinity always.
    const bool fifo_ok = !r.fifo.applied || sched_getscheduler(tid) == SCHED_FIFO;
    stop = 1;
    other.join();
    _exit(r.affinity.applied && r.affinity.threads == 2 && pinned && fifo_ok ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the other thread was not given the affinity / FIFO";
}

}  // namespace
}  // namespace evoloco
