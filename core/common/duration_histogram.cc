#include "core/common/duration_histogram.h"

#include <algorithm>

namespace fleetslam {

void DurationHistogram::Observe(double seconds) {
  const auto it = std::lower_bound(kUpperBoundsS.begin(), kUpperBoundsS.end(), seconds);
  if (it != kUpperBoundsS.end()) ++counts_[static_cast<std::size_t>(it - kUpperBoundsS.begin())];
  ++count_;
  sum_s_ += seconds;
}

uint64_t DurationHistogram::CumulativeCount(std::size_t k) const {
  uint64_t n = 0;
  for (std::size_t i = 0; i <= k && i < counts_.size(); ++i) n += counts_[i];
  return n;
}

}  // namespace fleetslam
