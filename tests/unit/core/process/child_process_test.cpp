// Child processes (core/process): start, exit status, output, stop, errors, process groups.
#include "core/process/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace evoloco {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() /
         ("evoloco-child-process-" + std::to_string(getpid()) + "-" + name);
}

TEST(ChildProcess, ExitStatusAndName) {
  ChildProcess p({"/bin/sh", "-c", "exit 3"});
  EXPECT_EQ(p.name(), "sh");
  EXPECT_EQ(p.wait_for(20s), 3);
  EXPECT_FALSE(p.running());
  EXPECT_EQ(p.poll(), 3);
}

TEST(ChildProcess, OutputGoesToTheLogFile) {
  const fs::path log = scratch("log.txt");
  {
    ChildProcess p({"/bin/sh", "-c", "echo out; echo err >&2"}, logged_child(log));
    ASSERT_EQ(p.wait_for(20s), 0);
  }
  EXPECT_EQ(read_all(log), "out\nerr\n");
  fs::remove(log);
}

TEST(ChildProcess, OutputGoesToAPipe) {
  int fds[2];
  ASSERT_EQ(pipe2(fds, O_CLOEXEC), 0);
  SpawnOptions o;
  o.output_fd = fds[1];
  ChildProcess p({"/bin/sh", "-c", "printf hello"}, o);
  close(fds[1]);
  char buf[16] = {};
  std::string got;
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) got.append(buf, static_cast<size_t>(n));
  close(fds[0]);
  EXPECT_EQ(got, "hello");
  EXPECT_EQ(p.wait_for(20s), 0);
}

TEST(ChildProcess, StopTerminatesAndKillsTheStubborn) {
  ChildProcess polite({"/bin/sleep", "60"});
  EXPECT_EQ(polite.stop(10s), 128 + SIGTERM);
  // Ignores SIGTERM: killed after the grace period.
  ChildProcess stubborn({"/bin/sh", "-c", "trap '' TERM; while :; do sleep 0.05; done"});
  std::this_thread::sleep_for(200ms);  // let the shell install its trap
  EXPECT_EQ(stubborn.stop(300ms), 128 + SIGKILL);
}

TEST(ChildProcess, AMissingProgramIsNamed) {
  try {
    ChildProcess p({"/nonexistent/evoloco-nothing", "--help"});
    FAIL() << "started";
  } catch (const SpawnError& e) {
    EXPECT_EQ(e.error(), ENOENT);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/evoloco-nothing"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ChildProcess({}), SpawnError);
}

TEST(ChildProcess, AnUnwritableLogIsAnError) {
  EXPECT_THROW(ChildProcess({"/bin/true"}, logged_child("/nonexistent/dir/log.txt")), SpawnError);
}

TEST(ChildProcess, OwnGroupSignalsReachGrandchildren) {
  const fs::path pid_file = scratch("grandchild.pid");
  SpawnOptions o;
  o.own_process_group = true;
  ChildProcess p({"/bin/sh", "-c", "sleep 60 & echo $! > " + pid_file.string() + "; wait"}, o);
  for (int i = 0; i < 1000 && read_all(pid_file).empty(); ++i) std::this_thread::sleep_for(10ms);
  const pid_t grandchild = static_cast<pid_t>(std::stol(read_all(pid_file)));
  EXPECT_EQ(getpgid(grandchild), p.pid());
  EXPECT_EQ(p.stop(10s), 128 + SIGTERM);
  // The grandchild got the group's SIGTERM too: gone, or a zombie until init reaps it.
  const auto gone = [&] {
    if (kill(grandchild, 0) != 0) return true;
    std::ifstream stat("/proc/" + std::to_string(grandchild) + "/stat");
    std::string pid_s, comm, state;
    return static_cast<bool>(stat >> pid_s >> comm >> state) && state == "Z";
  };
  for (int i = 0; i < 1000 && !gone(); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_TRUE(gone());
  fs::remove(pid_file);
}

TEST(ChildProcess, ExitStatusDecodesSignals) {
  EXPECT_EQ(exit_status(0), 0);
  EXPECT_EQ(exit_status(7 << 8), 7);
  EXPECT_EQ(exit_status(SIGKILL), 128 + SIGKILL);
}

}  // namespace
}  // namespace evoloco
