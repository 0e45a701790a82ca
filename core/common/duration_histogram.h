// Durations counted into fixed buckets (1 ms to 10 s), so that a server can export how long its solves and
// searches take as a distribution (Prometheus histograms, server/metrics.h) without the engine knowing the
// exporter. A plain value: copied with the status it is part of.
#pragma once

#include <array>
#include <cstdint>

namespace fleetslam {

class DurationHistogram {
 public:
  // Upper bounds of the buckets, seconds; above the last: only in count() (Prometheus' +Inf bucket).
  static constexpr std::array<double, 13> kUpperBoundsS = {0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
                                                            0.25,  0.5,    1.0,   2.5,  5.0,   10.0};

  void Observe(double seconds);

  uint64_t count() const { return count_; }
  double sum_s() const { return sum_s_; }
  // Observations <= kUpperBoundsS[k] (cumulative, as Prometheus exposes them).
  uint64_t CumulativeCount(std::size_t k) const;

 private:
  std::array<uint64_t, kUpperBoundsS.size()> counts_{};  // per bucket, not cumulative
  uint64_t count_ = 0;
  double sum_s_ = 0.0;
};

}  // namespace fleetslam
