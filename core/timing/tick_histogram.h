#pragma once
// A histogram of durations with 1 us bins, for per-tick figures of a control loop (period,
// compute time, wake-up lateness) over runs of any length: add() never allocates, so it can
// run inside the loop; the buffer is sized once at construction.
//
//   TickHistogram compute(20'000);          // bins for 0..20 ms; longer samples are clamped
//   compute.add_ns(t1 - t0);                //   into the last bin, the exact max is kept
//   compute.percentile_us(0.99);
#include <cstdint>
#include <string>
#include <vector>

namespace evoloco {

class TickHistogram {
 public:
  explicit TickHistogram(int max_us = 100'000);

  void add_ns(int64_t ns);
  void clear();

  int64_t count() const { return count_; }
  double mean_us() const;
  double max_us() const { return max_ns_ * 1e-3; }
  double min_us() const { return count_ ? min_ns_ * 1e-3 : 0; }
  /// Nearest-rank percentile (q in [0, 1]) at 1 us resolution: the upper edge of the bin that
  /// holds the rank-ceil(q n) sample, never above the exact max. 0 when empty.
  double percentile_us(double q) const;
  /// Samples that fell beyond the histogram's range (counted in the last bin).
  int64_t clamped() const { return clamped_; }
  /// Samples of threshold_us or more (at 1 us resolution).
  int64_t count_above_us(int threshold_us) const;

 private:
  std::vector<uint32_t> bins_;  ///< bins_[i]: samples in [i, i+1) us
  int64_t count_ = 0;
  int64_t clamped_ = 0;
  int64_t sum_ns_ = 0;
  int64_t max_ns_ = 0;
  int64_t min_ns_ = 0;
};

}  // namespace evoloco
