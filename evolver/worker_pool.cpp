#include "evolver/worker_pool.h"

namespace evoloco {

WorkerPool::WorkerPool(int workers) {
  threads_.reserve(static_cast<size_t>(workers));
  for (int t = 1; t <= workers; ++t) threads_.emplace_back([this, t] { loop(t); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(m_);
    stop_ = true;
  }
  start_.notify_all();
  for (auto& t : threads_) t.join();
}

void WorkerPool::run(const std::function<void(int)>& job) {
  {
    std::lock_guard lock(m_);
    job_ = &job;
    pending_ = workers();
    ++generation_;
  }
  start_.notify_all();
  job(0);
  std::unique_lock lock(m_);
  done_.wait(lock, [&] { return pending_ == 0; });
  job_ = nullptr;
}

void WorkerPool::loop(int index) {
  uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* job;
    {
      std::unique_lock lock(m_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      job = job_;
    }
    (*job)(index);
    {
      std::lock_guard lock(m_);
      --pending_;
    }
    done_.notify_one();
  }
}

}  // namespace evoloco
