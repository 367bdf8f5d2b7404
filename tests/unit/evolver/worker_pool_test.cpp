// WorkerPool runs every job on the caller (index 0) and each worker (1..n) exactly once per run,
// and returns only when all of them have finished.
#include "evolver/worker_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace evoloco {
namespace {

TEST(WorkerPool, EveryIndexOncePerRunAndRunWaitsForAll) {
  for (int workers : {0, 1, 3}) {
    WorkerPool pool(workers);
    EXPECT_EQ(pool.workers(), workers);
    std::vector<int> calls(static_cast<size_t>(workers) + 1, 0);
    std::atomic<int> finished{0};
    for (int r = 0; r < 200; ++r) {
      pool.run([&](int i) {
        if (r % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        ++calls[static_cast<size_t>(i)];  // each index is one thread: no race
        ++finished;
      });
      ASSERT_EQ(finished.load(), (r + 1) * (workers + 1)) << "run returned before all finished";
    }
    for (int c : calls) EXPECT_EQ(c, 200);
  }
}

}  // namespace
}  // namespace evoloco
