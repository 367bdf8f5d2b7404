#include "evolver/batch_stream.h"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace evoloco {

struct SerialBatchStream::State {
  struct Job {
    std::span<const float> genomes;
    std::span<Evaluation> out;
    bool done = false;
    double seconds = 0;
    std::exception_ptr error;
  };
  BatchEvaluator& eval;
  std::mutex m;
  std::condition_variable cv;
  std::deque<Job> jobs;  // front: the oldest not waited for
  size_t running = 0;    // index in jobs of the next job to run
  bool busy = false, stop = false;
  std::thread thread;

  explicit State(BatchEvaluator& e) : eval(e), thread([this] { loop(); }) {}

  void loop() {
    std::unique_lock lock(m);
    for (;;) {
      cv.wait(lock, [&] { return stop || running < jobs.size(); });
      if (stop) return;
      Job& job = jobs[running];  // deque: references survive push_back
      busy = true;
      lock.unlock();
      const auto t0 = std::chrono::steady_clock::now();
      std::exception_ptr error;
      try {
        eval.evaluate(job.genomes, job.out);
      } catch (...) {
        error = std::current_exception();
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      lock.lock();
      job.done = true;
      job.seconds = s;
      job.error = error;
      busy = false;
      ++running;
      cv.notify_all();
    }
  }
};

SerialBatchStream::SerialBatchStream(BatchEvaluator& evaluator)
    : s_(std::make_unique<State>(evaluator)) {}

SerialBatchStream::~SerialBatchStream() {
  cancel();
  {
    std::lock_guard lock(s_->m);
    s_->stop = true;
  }
  s_->cv.notify_all();
  s_->thread.join();
}

void SerialBatchStream::submit(std::span<const float> genomes, std::span<Evaluation> out) {
  {
    std::lock_guard lock(s_->m);
    State::Job job;
    job.genomes = genomes;
    job.out = out;
    s_->jobs.push_back(std::move(job));
  }
  s_->cv.notify_all();
}

double SerialBatchStream::wait() {
  std::unique_lock lock(s_->m);
  if (s_->jobs.empty()) throw std::logic_error("BatchStream: wait() without a batch");
  s_->cv.wait(lock, [&] { return s_->jobs.front().done; });
  State::Job job = s_->jobs.front();
  s_->jobs.pop_front();
  --s_->running;
  if (job.error) std::rethrow_exception(job.error);
  return job.seconds;
}

void SerialBatchStream::cancel() {
  std::unique_lock lock(s_->m);
  // The running job finishes (evaluate() cannot be interrupted); the queued ones are dropped.
  if (s_->running < s_->jobs.size()) s_->jobs.resize(s_->running + (s_->busy ? 1 : 0));
  s_->cv.wait(lock, [&] { return !s_->busy; });
  s_->jobs.clear();
  s_->running = 0;
}

}  // namespace evoloco
