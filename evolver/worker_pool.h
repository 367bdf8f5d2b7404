#pragma once
// A fixed set of threads that run one job at a time together with the caller: run(job) calls
// job(0) on the calling thread and job(1) .. job(workers) on the pool, and returns when all
// have returned. Starting a thread costs 0.4-0.6 ms on this VM, as much as evaluating a
// generation of random policies, so the evaluator keeps its threads.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace evoloco {

class WorkerPool {
 public:
  explicit WorkerPool(int workers);  // threads besides the caller; 0 is allowed
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int workers() const { return static_cast<int>(threads_.size()); }
  /// Not reentrant; one caller at a time. job must not throw.
  void run(const std::function<void(int)>& job);

 private:
  void loop(int index);

  std::mutex m_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* job_ = nullptr;
  uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace evoloco
