// Evaluation as a stream of batches (evolver/batch_stream.h): batches queued ahead give the
// same results as evaluating each alone, for the batched evaluator (its lanes go on from one
// batch into the next) and for any evaluator through SerialBatchStream; cancel() drops what
// is queued and leaves the evaluator usable.
#include "evolver/batch_stream.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <thread>

#include "evolver/batched_evaluator.h"
#include "evolver/scalar_evaluator.h"
#include "tests/support/srbd_fixtures.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using testing::config_setup;
using testing::random_genomes;

void expect_same(const std::vector<Evaluation>& a, const std::vector<Evaluation>& b,
                 const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].valid, b[i].valid) << what << " genome " << i;
    EXPECT_EQ(a[i].fitness, b[i].fitness) << what << " genome " << i;
    EXPECT_EQ(a[i].final_x, b[i].final_x) << what << " genome " << i;
    EXPECT_EQ(a[i].final_y, b[i].final_y) << what << " genome " << i;
    EXPECT_EQ(a[i].cell, b[i].cell) << what << " genome " << i;
    EXPECT_EQ(a[i].steps, b[i].steps) << what << " genome " << i;
  }
}

// Three batches of different sizes (mixed episode lengths: random policies of two ranges fall
// at different times) queued before the first is waited for, against evaluate() of each.
void check_streamed(BatchEvaluator& reference, BatchStream& stream, const std::string& what,
                    const std::vector<int>& sizes = {37, 256, 5}) {
  const int P = reference.num_params();
  std::vector<std::vector<float>> genomes;
  std::vector<std::vector<Evaluation>> alone, streamed;
  for (size_t b = 0; b < sizes.size(); ++b) {
    genomes.push_back(random_genomes(sizes[b], P, b == 1 ? 0.3f : 0.1f, 11 + b));
    alone.emplace_back(static_cast<size_t>(sizes[b]));
    streamed.emplace_back(static_cast<size_t>(sizes[b]));
    reference.evaluate(genomes[b], alone[b]);
  }
  for (size_t b = 0; b < sizes.size(); ++b) stream.submit(genomes[b], streamed[b]);
  for (size_t b = 0; b < sizes.size(); ++b) {
    const double busy_s = stream.wait();
    EXPECT_GE(busy_s, 0.0);
    expect_same(alone[b], streamed[b], what + " batch " + std::to_string(b));
  }
}

TEST(BatchStream, BatchedLanesGoOnIntoTheNextBatchWithTheSameResults) {
  const SrbdWorld world(config_setup("trot.ini"));
  for (int threads : {1, 2}) {
    BatchedEvaluator reference(world, 180, 1), streamed(world, 180, threads);
    check_streamed(reference, streamed, "batched, " + std::to_string(threads) + " threads");
  }
}

// Batches smaller than a thread's reserve of tasks (evolver/batched_evaluator.cpp: a thread
// takes tasks of the next batches ahead) and empty ones (a rank's share can be empty):
// every batch completes, with the results of evaluate().
TEST(BatchStream, SmallAndEmptyBatchesCompleteWithTheSameResults) {
  const SrbdWorld world(config_setup("trot.ini"));
  BatchedEvaluator reference(world, 180, 1), streamed(world, 180, 2);
  check_streamed(reference, streamed, "small batches", {0, 1, 3, 0, 2, 17, 1, 0});
}

TEST(BatchStream, RobustEnsemblesStreamWithTheSameResults) {
  SrbdSetup setup = config_setup("trot-robust.ini");
  ASSERT_GT(setup.robust.episodes, 1);
  const SrbdWorld world(setup);
  BatchedEvaluator reference(world, 180, 1), streamed(world, 180, 2);
  check_streamed(reference, streamed, "robust batched");
}

TEST(BatchStream, SerialStreamRunsAnyEvaluator) {
  const SrbdWorld world(config_setup("trot.ini"));
  ScalarEvaluator reference(world, 180, 1), scalar(world, 180, 2);
  SerialBatchStream stream(scalar);
  check_streamed(reference, stream, "scalar through SerialBatchStream");
  EXPECT_THROW(stream.wait(), std::logic_error);
}

TEST(BatchStream, CancelDropsQueuedBatchesAndTheEvaluatorGoesOn) {
  const SrbdWorld world(config_setup("trot.ini"));
  const int P = BatchedEvaluator(world, 180, 1).num_params();
  const auto a = random_genomes(512, P, 0.1f, 3), b = random_genomes(512, P, 0.1f, 4);
  std::vector<Evaluation> out_a(512), out_b(512);
  // Declared after the buffers it writes: its destructor lets the running lanes finish into
  // out_a (destroyed before it, they were written after free: a crash under load).
  BatchedEvaluator ev(world, 180, 2);
  ev.submit(a, out_a);
  ev.submit(b, out_b);
  EXPECT_THROW(ev.evaluate(a, out_a), std::logic_error);  // not while batches are queued
  ev.cancel();
  EXPECT_THROW(ev.wait(), std::logic_error);  // nothing left to wait for
  std::vector<Evaluation> again(512), reference(512);
  ev.evaluate(b, again);
  BatchedEvaluator(world, 180, 1).evaluate(b, reference);
  expect_same(reference, again, "after cancel");
  // And a cancel with nothing queued, then the destructor with a batch queued, return.
  ev.cancel();
  ev.submit(a, out_a);
}

// While no caller waits, a thread whose lanes are partly idle with nothing queued sleeps,
// holding the episodes it runs (BatchedEvaluator::Stream::waiters): wait() and cancel() must
// wake it, and the results stay those of evaluate(). 37 genomes on 2 x 16 lanes leave lanes
// idle; the pauses give the threads time to go to sleep before the caller comes back.
TEST(BatchStream, ThreadsSleepingWithIdleLanesFinishWhenACallerComes) {
  const SrbdWorld world(config_setup("trot.ini"));
  const int P = BatchedEvaluator(world, 180, 1).num_params();
  const auto a = random_genomes(37, P, 0.1f, 5), b = random_genomes(37, P, 0.3f, 6);
  std::vector<Evaluation> ref_a(37), ref_b(37), out_a(37), out_b(37);
  BatchedEvaluator(world, 180, 1).evaluate(a, ref_a);
  BatchedEvaluator(world, 180, 1).evaluate(b, ref_b);
  BatchedEvaluator ev(world, 180, 2);
  for (int round = 0; round < 3; ++round) {
    ev.submit(a, out_a);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ev.submit(b, out_b);  // wakes the threads: b's genomes fill the idle lanes
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ev.wait();
    expect_same(ref_a, out_a, "a, round " + std::to_string(round));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ev.wait();
    expect_same(ref_b, out_b, "b, round " + std::to_string(round));
  }
  ev.submit(a, out_a);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ev.cancel();  // returns: the sleeping threads finish their episodes
  ev.submit(b, out_b);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  // The destructor, with the batch queued and threads asleep, returns.
}

}  // namespace
}  // namespace evoloco
