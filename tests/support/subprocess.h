#pragma once
// Test helpers: child processes of the project's programs, paths to binaries and sources, and
// scratch directories. Child processes are killed (SIGKILL) when their Subprocess is destroyed,
// so a failing test never leaves processes behind.
#include <sys/types.h>
#include <time.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/process/child_process.h"

namespace evoloco::testing {

// A child process of a test (core/process/child_process.h), killed (SIGKILL) when destroyed.
class Subprocess : public ChildProcess {
 public:
  // Starts argv[0] (a path) with its arguments; stdout and stderr go to log_file when given
  // (else they are inherited). Throws SpawnError (a std::runtime_error) when it cannot start.
  explicit Subprocess(std::vector<std::string> argv, const std::filesystem::path& log_file = {})
      : ChildProcess(std::move(argv), options(log_file)) {}
  // SIGTERM, wait up to grace, then SIGKILL. Returns the exit status.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(2000)) {
    return ChildProcess::stop(grace);
  }

 private:
  static SpawnOptions options(const std::filesystem::path& log_file) {
    SpawnOptions o;
    o.log_file = log_file;
    return o;
  }
};

// A project program in build/bin (from $EVOLOCO_BIN_DIR, set by ctest).
std::filesystem::path bin_path(const std::string& program);
// A file of the source tree, e.g. source_path("config/robots/anymal.ini").
std::filesystem::path source_path(const std::string& relative);
// A fresh empty directory under the system temp dir, removed when the object dies.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag);
  ~ScratchDir();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The whole content of a text file ("" when it cannot be read), e.g. a child process's log.
std::string read_text(const std::filesystem::path& path);

// True when multicast LCM works here (inside scripts/netns-run, or a host with a route).
bool udpm_available();

// Polls pred every few ms until true or timeout; returns its last value.
template <class Pred>
bool eventually(Pred&& pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    struct timespec ts {
      0, 2'000'000
    };
    nanosleep(&ts, nullptr);
  }
  return pred();
}

}  // namespace evoloco::testing
