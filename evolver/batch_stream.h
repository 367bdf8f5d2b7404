#pragma once
// Evaluation as a stream of batches: the evolver submits batch g+1 before batch g is done, so
// the evaluator's lanes freed by the end of batch g take genomes of batch g+1 at once instead
// of idling until the longest episode of g ends (the "lane drain"), and its threads sleep only
// when nothing is queued. Results are written by index and an episode's numbers depend only on
// its genome, so streaming changes no result (docs/evolver.md, "Pipeline").
#include <cstdint>
#include <memory>
#include <span>

#include "evolver/batch_evaluator.h"

namespace evoloco {

class BatchStream {
 public:
  virtual ~BatchStream() = default;
  /// Queues a batch (out.size() genomes of num_params values, back to back) and returns at
  /// once. genomes and out must stay valid until the wait() that returns this batch, or
  /// cancel() (the evaluator's destructor cancels: destroy it before the buffers).
  virtual void submit(std::span<const float> genomes, std::span<Evaluation> out) = 0;
  /// Blocks until the oldest batch submitted and not yet waited for is written. Returns the
  /// seconds the evaluator spent on it alone (from its first episode, or the end of the batch
  /// before it if later, to its last result). Rethrows what the evaluation threw.
  virtual double wait() = 0;
  /// Drops every batch not yet waited for (their results may be partly written) and returns
  /// when no thread touches them any more.
  virtual void cancel() = 0;
};

/// Any BatchEvaluator as a stream: its evaluate() on one kept background thread, one batch
/// after the other (no overlap between batches inside the evaluator).
class SerialBatchStream : public BatchStream {
 public:
  explicit SerialBatchStream(BatchEvaluator& evaluator);
  ~SerialBatchStream() override;
  void submit(std::span<const float> genomes, std::span<Evaluation> out) override;
  double wait() override;
  void cancel() override;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// Cancels the stream's batches when it goes out of scope unless release()d: a run left by an
/// exception leaves no thread writing into its buffers.
class CancelOnExit {
 public:
  explicit CancelOnExit(BatchStream& s) : s_(&s) {}
  ~CancelOnExit() {
    if (s_) s_->cancel();
  }
  CancelOnExit(const CancelOnExit&) = delete;
  CancelOnExit& operator=(const CancelOnExit&) = delete;
  void release() { s_ = nullptr; }

 private:
  BatchStream* s_;
};

}  // namespace evoloco
