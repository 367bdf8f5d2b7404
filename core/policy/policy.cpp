#include "core/policy/policy.h"

#include <cmath>

namespace evoloco {

void policy_forward(const PolicyShape& shape, std::span<const float> params,
                    std::span<const double> input, std::span<double> output) {
  const int I = shape.num_inputs, H = shape.num_hidden, O = shape.num_outputs;
  const float* w1 = params.data();
  const float* b1 = w1 + H * I;
  const float* w2 = b1 + H;
  const float* b2 = w2 + O * H;
  std::array<double, kMaxPolicyHidden> hidden;
  for (int h = 0; h < H; ++h) {
    double a = b1[h];
    const float* row = w1 + h * I;
    for (int i = 0; i < I; ++i) a += static_cast<double>(row[i]) * input[i];
    hidden[h] = std::tanh(a);
  }
  for (int o = 0; o < O; ++o) {
    double a = b2[o];
    const float* row = w2 + o * H;
    for (int h = 0; h < H; ++h) a += static_cast<double>(row[h]) * hidden[h];
    output[o] = std::tanh(a);
  }
}

}  // namespace evoloco
