#pragma once
// A child process of the benchmark (simulator, controller): started with its output in a log
// file, stopped with SIGTERM then SIGKILL, and killed when the object dies or the benchmark
// itself dies (PR_SET_PDEATHSIG), so no run leaves processes behind.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace evoloco {

class ChildProcess {
 public:
  // argv[0] is a path. Throws std::runtime_error when it cannot be started.
  ChildProcess(std::vector<std::string> argv, const std::filesystem::path& log_file);
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  // Exit status (128 + signal when killed); nullopt while running / on timeout.
  std::optional<int> poll();
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  // SIGTERM, wait up to grace, then SIGKILL; returns the exit status.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));

 private:
  pid_t pid_ = -1;
  std::string name_;
  std::optional<int> status_;
};

}  // namespace evoloco
