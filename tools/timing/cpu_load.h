#pragma once
// A CPU load generator: N child processes that each keep one CPU busy (arithmetic and writes
// over a 4 MiB buffer, so caches are disturbed too) at normal priority until the object dies.
// Child processes rather than threads, so the benchmark's own scheduling settings stay apart.
#include <sys/types.h>

#include <vector>

namespace evoloco {

class CpuLoad {
 public:
  explicit CpuLoad(int workers);
  CpuLoad(const CpuLoad&) = delete;
  CpuLoad& operator=(const CpuLoad&) = delete;
  ~CpuLoad();  ///< SIGKILL and reap every worker

  int workers() const { return static_cast<int>(pids_.size()); }
  const std::vector<pid_t>& pids() const { return pids_; }

 private:
  std::vector<pid_t> pids_;
};

}  // namespace evoloco
