#include "core/eval/boundary_metrics.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

Polyline Line(double y, double x0, double x1) { return {{x0, y}, {x1, y}}; }

TEST(BoundaryMetricsTest, PerfectDetectionScoresOne) {
  const BoundaryFrame f{Rigid2d(), {Line(3.5, -50, 50), Line(-3.5, -50, 50)}, {Line(3.5, -50, 50), Line(-3.5, -50, 50)}};
  const auto m = EvaluateBoundaries({f, f}, {});
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(m->f_score, 1.0);
  EXPECT_DOUBLE_EQ(m->detection_rate, 1.0);
  EXPECT_DOUBLE_EQ(m->tpr, 1.0);
  EXPECT_DOUBLE_EQ(m->fpr, 0.0);
}

TEST(BoundaryMetricsTest, MissingOneSideHalvesRecallAndOnlyCountsWithin30m) {
  const BoundaryFrame f{Rigid2d(), {Line(3.5, -50, 50)}, {Line(3.5, -50, 50), Line(-3.5, -50, 50)}};
  const auto m = EvaluateBoundaries({f}, {});
  EXPECT_DOUBLE_EQ(m->precision, 1.0);
  EXPECT_NEAR(m->recall, 0.5, 0.01);
  EXPECT_EQ(m->frames_correct, 0u);  // F = 0.67 < 0.8
  // A boundary 40 m away is out of range on both sides: nothing to score, nothing wrong.
  const BoundaryFrame far{Rigid2d(), {Line(40.0, -50, 50)}, {Line(3.5, -50, 50)}};
  const auto mf = EvaluateBoundaries({far}, {});
  EXPECT_DOUBLE_EQ(mf->recall, 0.0);
  EXPECT_DOUBLE_EQ(mf->fpr, 0.0);
}

TEST(BoundaryMetricsTest, OffsetWithinToleranceAndPseudoFrames) {
  const BoundaryFrame shifted{Rigid2d(), {Line(3.8, -20, 20)}, {Line(3.5, -20, 20)}};
  EXPECT_GT(EvaluateBoundaries({shifted}, {})->f_score, 0.95);
  BoundaryMetricsOptions strict;
  strict.tolerance_m = 0.0;
  EXPECT_DOUBLE_EQ(EvaluateBoundaries({shifted}, strict)->f_score, 0.0);
  // A frame with a detection where there is no road counts against the detection rate.
  const BoundaryFrame good{Rigid2d(), {Line(3.5, -20, 20)}, {Line(3.5, -20, 20)}};
  const BoundaryFrame pseudo{Rigid2d(), {Line(3.5, -20, 20)}, {}};
  const auto m = EvaluateBoundaries({good, pseudo}, {});
  EXPECT_EQ(m->frames_pseudo, 1u);
  EXPECT_DOUBLE_EQ(m->detection_rate, 0.5);
  EXPECT_DOUBLE_EQ(m->fpr, 1.0);  // as many false cells as true ones
}

}  // namespace
}  // namespace fleetslam
