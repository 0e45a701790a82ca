#include "core/common/duration_histogram.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

TEST(DurationHistogramTest, CountsIntoCumulativeBucketsWithTheirUpperBoundsIncluded) {
  DurationHistogram h;
  EXPECT_EQ(h.count(), 0u);
  for (double s : {0.0005, 0.001, 0.003, 0.2, 12.0}) h.Observe(s);
  EXPECT_EQ(h.count(), 5u);
  EXPECT_DOUBLE_EQ(h.sum_s(), 0.0005 + 0.001 + 0.003 + 0.2 + 12.0);
  EXPECT_EQ(h.CumulativeCount(0), 2u) << "<= 1 ms: the bound itself is in";
  EXPECT_EQ(h.CumulativeCount(1), 2u);  // <= 2.5 ms
  EXPECT_EQ(h.CumulativeCount(2), 3u);  // <= 5 ms
  EXPECT_EQ(h.CumulativeCount(7), 4u);  // <= 250 ms
  EXPECT_EQ(h.CumulativeCount(DurationHistogram::kUpperBoundsS.size() - 1), 4u) << "12 s is only in +Inf";
}

}  // namespace
}  // namespace fleetslam
