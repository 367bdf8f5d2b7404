#include "tools/timing/cpu_load.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <thread>

namespace evoloco {
namespace {

// User + system CPU time of a process in clock ticks (/proc/PID/stat fields 14 and 15).
long cpu_ticks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::string field;
  long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stol(field);
    if (i == 15) stime = std::stol(field);
  }
  return utime + stime;
}

TEST(CpuLoad, WorkersBurnCpuUntilTheLoadIsDestroyed) {
  std::vector<pid_t> pids;
  {
    CpuLoad load(2);
    ASSERT_EQ(load.workers(), 2);
    pids = load.pids();
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    for (const pid_t pid : pids) {
      EXPECT_EQ(kill(pid, 0), 0);
      // At least 5% of the time on a CPU, however busy the machine is.
      EXPECT_GT(cpu_ticks(pid), sysconf(_SC_CLK_TCK) * 3 / 100) << "worker " << pid;
    }
  }
  for (const pid_t pid : pids) {
    EXPECT_EQ(kill(pid, 0), -1);
    EXPECT_EQ(errno, ESRCH);
  }
}

TEST(CpuLoad, ZeroWorkersIsNoLoad) {
  CpuLoad load(0);
  EXPECT_EQ(load.workers(), 0);
}

}  // namespace
}  // namespace evoloco
