#pragma once
// One kept thread that runs one job at a time while the caller does other work: the evolver
// evaluates batch g on it while the main thread verifies and inserts generation g-1 and makes
// batch g+1 (evolver/evolver_run.h). Starting a thread per batch would cost 0.4-0.6 ms on this
// VM (evolver/worker_pool.h).
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace evoloco {

class BackgroundThread {
 public:
  BackgroundThread();
  ~BackgroundThread();
  BackgroundThread(const BackgroundThread&) = delete;
  BackgroundThread& operator=(const BackgroundThread&) = delete;

  /// Starts job on the thread; the previous job must have been waited for.
  void start(std::function<void()> job);
  /// Waits for the job; rethrows what it threw.
  void wait();

 private:
  void loop();
  std::mutex m_;
  std::condition_variable cv_;
  std::function<void()> job_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace evoloco
