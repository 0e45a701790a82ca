#include "core/eval/merge_metrics.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

TEST(MergeMetricsTest, ErrorOfTheRelativePose) {
  const Rigid2d truth({10.0, 0.0}, 0.0);
  const auto e = EvaluateRelativePose(Rigid2d({10.3, 0.4}, kPi / 180.0 * 2.0), truth);
  EXPECT_NEAR(e.translation_m, 0.5, 1e-12);
  EXPECT_NEAR(e.orientation_deg, 2.0, 1e-9);
  EXPECT_NEAR(EvaluateRelativePose(truth, truth).translation_m, 0.0, 1e-12);
}

}  // namespace
}  // namespace fleetslam
