#include "tools/timing/sample_stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace evoloco {

namespace {
double sorted_percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  q = std::clamp(q, 0.0, 1.0);
  const size_t rank = std::max<size_t>(1, static_cast<size_t>(std::ceil(q * sorted.size())));
  return sorted[rank - 1];
}
}  // namespace

double percentile(std::vector<double> samples, double q) {
  std::sort(samples.begin(), samples.end());
  return sorted_percentile(samples, q);
}

SampleStats summarize(std::vector<double> samples) {
  SampleStats s;
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  s.count = static_cast<int64_t>(samples.size());
  s.mean = std::accumulate(samples.begin(), samples.end(), 0.0) / samples.size();
  s.p50 = sorted_percentile(samples, 0.50);
  s.p99 = sorted_percentile(samples, 0.99);
  s.max = samples.back();
  s.min = samples.front();
  return s;
}

}  // namespace evoloco
