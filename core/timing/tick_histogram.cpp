#include "core/timing/tick_histogram.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace evoloco {

TickHistogram::TickHistogram(int max_us) {
  if (max_us < 1) throw std::invalid_argument("TickHistogram: max_us must be >= 1");
  bins_.assign(static_cast<size_t>(max_us), 0);
}

void TickHistogram::add_ns(int64_t ns) {
  ns = std::max<int64_t>(ns, 0);
  int64_t bin = ns / 1000;
  if (bin >= static_cast<int64_t>(bins_.size())) {
    bin = static_cast<int64_t>(bins_.size()) - 1;
    ++clamped_;
  }
  ++bins_[static_cast<size_t>(bin)];
  min_ns_ = count_ == 0 ? ns : std::min(min_ns_, ns);
  max_ns_ = std::max(max_ns_, ns);
  sum_ns_ += ns;
  ++count_;
}

void TickHistogram::clear() {
  std::fill(bins_.begin(), bins_.end(), 0);
  count_ = clamped_ = sum_ns_ = max_ns_ = min_ns_ = 0;
}

double TickHistogram::mean_us() const {
  return count_ ? static_cast<double>(sum_ns_) / count_ * 1e-3 : 0;
}

double TickHistogram::percentile_us(double q) const {
  if (count_ == 0) return 0;
  q = std::clamp(q, 0.0, 1.0);
  const int64_t rank = std::max<int64_t>(1, static_cast<int64_t>(std::ceil(q * count_)));
  int64_t seen = 0;
  for (size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= rank) return std::min(static_cast<double>(i + 1), max_us());
  }
  return max_us();
}

int64_t TickHistogram::count_above_us(int threshold_us) const {
  if (threshold_us < 0) return count_;
  int64_t n = 0;
  for (size_t i = static_cast<size_t>(threshold_us); i < bins_.size(); ++i) n += bins_[i];
  return n;
}

}  // namespace evoloco
