#include "core/odometry/dead_reckoning.h"

#include <gtest/gtest.h>

#include "core/common/math.h"
#include "core/common/time.h"

namespace fleetslam {
namespace {

TEST(DeadReckoningTest, StraightLine) {
  DeadReckoning dr;
  dr.AddWheelSpeed(SecondsToNanos(1.0), 10.0);
  const Rigid2d p = dr.PoseAt(SecondsToNanos(3.0));
  EXPECT_NEAR(p.x_m(), 20.0, 1e-9);
  EXPECT_NEAR(p.y_m(), 0.0, 1e-9);
}

TEST(DeadReckoningTest, FullCircleReturnsToStart) {
  DeadReckoning dr;
  const double v = 5.0, w = 0.5;
  dr.AddWheelSpeed(1, v);
  dr.AddYawRate(1, w);
  // Update in many small steps: the arc integration is exact, so the circle closes.
  const double period_s = 2.0 * kPi / w;
  for (int i = 1; i <= 100; ++i) dr.AdvanceTo(1 + SecondsToNanos(period_s * i / 100.0));
  const Rigid2d p = dr.PoseAt(1 + SecondsToNanos(period_s));
  EXPECT_NEAR(p.x_m(), 0.0, 1e-6);
  EXPECT_NEAR(p.y_m(), 0.0, 1e-6);
  EXPECT_NEAR(dr.distance_travelled_m(), v * period_s, 1e-3);
  // A quarter circle reaches (r, r) with r = v / w.
  DeadReckoning q;
  q.AddWheelSpeed(1, v);
  q.AddYawRate(1, w);
  const Rigid2d quarter = q.PoseAt(1 + SecondsToNanos(period_s / 4));
  EXPECT_NEAR(quarter.x_m(), v / w, 1e-6);
  EXPECT_NEAR(quarter.y_m(), v / w, 1e-6);
}

TEST(DeadReckoningTest, LateMeasurementNeverMovesThePoseBack) {
  DeadReckoning dr;
  dr.AddWheelSpeed(SecondsToNanos(1.0), 2.0);
  dr.AdvanceTo(SecondsToNanos(2.0));
  dr.AddYawRate(SecondsToNanos(1.5), 0.0);  // late
  EXPECT_NEAR(dr.PoseAt(SecondsToNanos(2.0)).x_m(), 2.0, 1e-9);
}

}  // namespace
}  // namespace fleetslam
