#pragma once
// The policy network of the paper: inputs -> one tanh hidden layer -> tanh outputs, with all
// parameters in one flat vector. For 4 feet it is 26-5-12.
//
// Flat parameter layout (P = H (I + 1) + O (H + 1) values, 207 for 26-5-12):
//   [0, H*I)              W1, hidden x input, row-major (W1[h][i] at h*I + i)
//   [H*I, H*I+H)          b1
//   [.., .. + O*H)        W2, output x hidden, row-major
//   [.., .. + O)          b2
// hidden = tanh(W1 s + b1); output = tanh(W2 hidden + b2), each in (-1, 1). How the outputs
// become forces is the episode's business (core/srbd/policy_runner.h).
#include <array>
#include <span>

#include "core/srbd/gait.h"
#include "core/srbd/policy_io.h"

namespace evoloco {

inline constexpr int kMaxPolicyInputs = policy_num_inputs(kMaxFeet);  // core/srbd/policy_io.h
inline constexpr int kMaxPolicyOutputs = policy_num_outputs(kMaxFeet);
inline constexpr int kMaxPolicyHidden = 32;

struct PolicyShape {
  int num_inputs = 26;
  int num_hidden = 5;
  int num_outputs = 12;

  static PolicyShape for_feet(int num_feet, int num_hidden = 5) {
    return {policy_num_inputs(num_feet), num_hidden, policy_num_outputs(num_feet)};
  }
  int num_params() const { return num_hidden * (num_inputs + 1) + num_outputs * (num_hidden + 1); }
  bool operator==(const PolicyShape&) const = default;
};

/// Evaluates the network for one input; params.size() must be shape.num_params().
/// Allocation-free. Parameters are float (as stored in archives), arithmetic is double.
void policy_forward(const PolicyShape& shape, std::span<const float> params,
                    std::span<const double> input, std::span<double> output);

}  // namespace evoloco
