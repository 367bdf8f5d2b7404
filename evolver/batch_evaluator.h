#pragma once
// The evaluator interface: a batch of flat parameter vectors in, one Evaluation per vector out
// (written by index). The scalar evaluator is the reference; a faster one (SIMD, more threads)
// must give the same results for the same inputs (see docs/evolver.md, "Order of operations").
#include <cstdint>
#include <span>

namespace evoloco {

struct Evaluation {
  bool valid = false;  // false: non-finite state, kept out of the archive
  double fitness = 0;
  double final_x = 0;  // m, COM displacement from the start, world
  double final_y = 0;
  double final_yaw = 0;  // rad, heading yaw at the end
  double heading = 0;    // rad, atan2(final_y, final_x)
  int cell = 0;          // heading bin
  int steps = 0;         // SRBD steps simulated
};

class BatchEvaluator {
 public:
  virtual ~BatchEvaluator() = default;
  virtual int num_params() const = 0;
  // genomes: out.size() vectors of num_params() values, back to back.
  virtual void evaluate(std::span<const float> genomes, std::span<Evaluation> out) = 0;
};

}  // namespace evoloco
