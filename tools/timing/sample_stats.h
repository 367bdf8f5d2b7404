#pragma once
// Summary figures of recorded samples (latencies, periods): count, mean, p50, p99, max.
#include <cstdint>
#include <vector>

namespace evoloco {

struct SampleStats {
  int64_t count = 0;
  double mean = 0, p50 = 0, p99 = 0, max = 0, min = 0;
};

/// Nearest-rank percentile of the samples (q in [0, 1]); 0 for no samples. Sorts a copy.
double percentile(std::vector<double> samples, double q);
SampleStats summarize(std::vector<double> samples);

}  // namespace evoloco
