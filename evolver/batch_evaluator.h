#pragma once
// The evaluator interface: a batch of flat parameter vectors in, one Evaluation per vector out
// (written by index). The scalar evaluator is the reference; a faster one (SIMD, more threads)
// must give the same results for the same inputs (see docs/evolver.md, "Order of operations").
#include <cstdint>
#include <span>

#include "core/srbd/episode.h"

namespace evoloco {

/// The result record of an evaluation: the core's EpisodeOutcome (core/srbd/episode.h), the
/// same type the scalar episode returns.
using Evaluation = EpisodeOutcome;

class BatchEvaluator {
 public:
  virtual ~BatchEvaluator() = default;
  virtual int num_params() const = 0;
  /// genomes: out.size() vectors of num_params() values, back to back.
  virtual void evaluate(std::span<const float> genomes, std::span<Evaluation> out) = 0;
};

}  // namespace evoloco
