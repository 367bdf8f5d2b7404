// The evolver's evaluation thread: runs each job on its own thread while the caller goes on,
// and wait() returns when it is done and rethrows what it threw.
#include "evolver/background_thread.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

namespace evoloco {
namespace {

TEST(BackgroundThread, RunsJobsOnAnotherThreadOneAfterAnother) {
  BackgroundThread bg;
  const auto caller = std::this_thread::get_id();
  for (int k = 0; k < 100; ++k) {
    std::thread::id ran_on;
    int value = 0;
    bg.start([&] {
      ran_on = std::this_thread::get_id();
      value = k;
    });
    bg.wait();
    EXPECT_NE(ran_on, caller);
    EXPECT_EQ(value, k);
  }
}

TEST(BackgroundThread, WaitRethrowsTheJobsErrorAndTheThreadGoesOn) {
  BackgroundThread bg;
  bg.start([] { throw std::runtime_error("boom"); });
  EXPECT_THROW(bg.wait(), std::runtime_error);
  std::atomic<bool> ran{false};
  bg.start([&] { ran = true; });
  bg.wait();
  EXPECT_TRUE(ran);
}

TEST(BackgroundThread, RefusesASecondJobWhileOneRuns) {
  BackgroundThread bg;
  std::atomic<bool> release{false};
  bg.start([&] {
    while (!release) std::this_thread::yield();
  });
  EXPECT_THROW(bg.start([] {}), std::logic_error);
  release = true;
  bg.wait();
}

}  // namespace
}  // namespace evoloco
