// Paths, routes and speed profiles: the geometry and kinematics every scenario is built on.
#include <gtest/gtest.h>

#include "core/common/math.h"
#include "tools/sim/path.h"
#include "tools/sim/route.h"
#include "tools/sim/speed_profile.h"

namespace fleetslam::sim {
namespace {

TEST(PathTest, OpenPathsStopAtTheirEnds) {
  Path p(Rigid2d({0.0, 0.0}, 0.0));
  p.Straight(10.0).SetOpen();
  EXPECT_NEAR(p.At(25.0).T_world_vehicle.x_m(), 10.0, 1e-9);
  EXPECT_NEAR(p.At(-5.0).T_world_vehicle.x_m(), 0.0, 1e-9);
}

TEST(PathTest, OffsetIsParallelAndKeepsTheTurns) {
  Path loop(Rigid2d({0.0, 0.0}, 0.0));
  for (int i = 0; i < 4; ++i) loop.Straight(100.0).Arc(20.0, kPi / 2);
  const Path right = loop.Offset(-2.0);  // outside of a left-turning loop: arcs of radius 22
  EXPECT_NEAR(right.length_m(), 400.0 + 2 * kPi * 22.0, 1e-9);
  for (double s = 0.0; s < right.length_m(); s += 7.3) {
    const Rigid2d T = right.At(s).T_world_vehicle;
    // Its point 2 m to the left is on the original loop, with the same heading.
    const Eigen::Vector2d back = T * Eigen::Vector2d(0.0, 2.0);
    double best = 1e9;
    for (double u = 0.0; u < loop.length_m(); u += 0.05) best = std::min(best, (loop.At(u).T_world_vehicle.translation() - back).norm());
    EXPECT_LT(best, 0.05) << "s = " << s;
  }
  EXPECT_NEAR(right.At(right.length_m() - 1e-9).T_world_vehicle.translation().norm(), 2.0, 1e-6);  // closed again
}

TEST(PathTest, ReversedDrivesTheSameCurveBackwards) {
  Path p(Rigid2d({1.0, 2.0}, 0.3));
  p.Straight(50.0).Arc(30.0, 1.0).Arc(60.0, -0.5).Straight(20.0).SetOpen();
  const Path r = p.Reversed();
  ASSERT_NEAR(r.length_m(), p.length_m(), 1e-9);
  for (double s = 0.0; s <= p.length_m(); s += 3.1) {
    const Rigid2d a = p.At(s).T_world_vehicle, b = r.At(p.length_m() - s).T_world_vehicle;
    EXPECT_NEAR((a.translation() - b.translation()).norm(), 0.0, 1e-6);
    EXPECT_NEAR(std::abs(NormalizeAngle(a.yaw_rad() - b.yaw_rad())), kPi, 1e-6);
  }
}

// The largest curvature step between samples 1 cm apart, over the whole path.
double MaxCurvatureStep(const Path& p) {
  double worst = 0.0, last = p.At(0.0).curvature_1pm;
  for (double s = 0.01; s <= p.length_m(); s += 0.01) {
    const double k = p.At(s).curvature_1pm;
    worst = std::max(worst, std::abs(k - last));
    last = k;
  }
  return worst;
}

void ExpectCloses(const Path& p) {
  const Rigid2d a = p.start(), b = p.End();
  EXPECT_LT((a.translation() - b.translation()).norm(), 0.01);
  EXPECT_LT(std::abs(NormalizeAngle(a.yaw_rad() - b.yaw_rad())), 0.001);
}

TEST(PathTest, TransitionsMakeCurvatureContinuousAndLoopsStillClose) {
  Path loop(Rigid2d({0.0, 0.0}, 0.0));
  for (int side = 0; side < 4; ++side) loop.Straight(side % 2 == 0 ? 120.0 : 60.0).Arc(15.0, kPi / 2);
  ASSERT_GT(MaxCurvatureStep(loop), 0.06);  // 1/15 at once
  const Path eased = loop.WithTransitions(10.0);
  EXPECT_LT(MaxCurvatureStep(eased), 1e-4);
  ExpectCloses(eased);
  // Outside the bends nothing moves: the middles of the straights are where they were.
  for (const Eigen::Vector2d& mid : {Eigen::Vector2d(60.0, 0.0), Eigen::Vector2d(135.0, 45.0)}) {
    double best = 1e9;
    for (double s = 0.0; s < eased.length_m(); s += 0.01) best = std::min(best, (eased.At(s).T_world_vehicle.translation() - mid).norm());
    EXPECT_LT(best, 0.01);
  }
  // The peak curvature is still 1/15 (centred transitions do not sharpen the bend), the turn is still 2π.
  double peak = 0.0;
  for (double s = 0.0; s < eased.length_m(); s += 0.05) peak = std::max(peak, eased.At(s).curvature_1pm);
  EXPECT_NEAR(peak, 1.0 / 15.0, 1e-3);
}

TEST(PathTest, PosesFollowTheCurvatureOfAClothoid) {
  Path p(Rigid2d({0.0, 0.0}, 0.0));
  p.Clothoid(40.0, 0.0, 0.05).SetOpen();  // heading 0.05 s² / 80
  EXPECT_NEAR(p.End().yaw_rad(), 0.05 * 40.0 / 2.0, 1e-9);
  // Integrated with 10 000 small steps for reference.
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) * 40.0 / n, th = 0.05 * s * s / 80.0;
    x += 40.0 / n * Eigen::Vector2d(std::cos(th), std::sin(th));
  }
  EXPECT_NEAR((p.End().translation() - x).norm(), 0.0, 1e-6);
  EXPECT_NEAR(p.At(20.0).curvature_1pm, 0.025, 1e-12);
}

TEST(PathTest, OffsetAndReversedStayExactWithTransitions) {
  Path p(Rigid2d({1.0, 2.0}, 0.3));
  p.Straight(80.0).Arc(30.0, 1.0).Arc(60.0, -0.5).Straight(60.0).SetOpen();
  const Path eased = p.WithTransitions(12.0);
  EXPECT_LT(MaxCurvatureStep(eased), 1e-4);
  const Path right = eased.Offset(-2.0);
  EXPECT_LT(MaxCurvatureStep(right), 1e-4);
  for (double s = 0.0; s < right.length_m(); s += 3.7) {
    const PathPoint q = right.At(s);
    const Eigen::Vector2d back = q.T_world_vehicle * Eigen::Vector2d(0.0, 2.0);
    double best = 1e9, yaw = 0.0;
    for (double u = 0.0; u <= eased.length_m(); u += 0.01) {
      const Rigid2d T = eased.At(u).T_world_vehicle;
      const double d = (T.translation() - back).norm();
      if (d < best) best = d, yaw = T.yaw_rad();
    }
    EXPECT_LT(best, 0.01) << "s = " << s;
    EXPECT_LT(std::abs(NormalizeAngle(yaw - q.T_world_vehicle.yaw_rad())), 0.002) << "s = " << s;
  }
  const Path r = eased.Reversed();
  ASSERT_NEAR(r.length_m(), eased.length_m(), 1e-9);
  for (double s = 0.0; s <= eased.length_m(); s += 3.1) {
    const PathPoint a = eased.At(s), b = r.At(eased.length_m() - s);
    EXPECT_NEAR((a.T_world_vehicle.translation() - b.T_world_vehicle.translation()).norm(), 0.0, 1e-6);
    EXPECT_NEAR(a.curvature_1pm, -b.curvature_1pm, 1e-9);
  }
}

TEST(RouteTest, RoutesWithTransitionsThroughARoundaboutStillClose) {
  const Path route = RouteBuilder({50.0, 0.0})
                         .Corner({200.0, 0.0}, 7.0)
                         .Roundabout({200.0, 150.0}, 14.0, 12.0)
                         .Corner({200.0, 300.0}, 7.0)
                         .Corner({0.0, 300.0}, 7.0)
                         .Corner({0.0, 0.0}, 7.0)
                         .Close();
  const Path eased = route.WithTransitions(10.0);
  EXPECT_LT(MaxCurvatureStep(eased), 1e-3);
  ExpectCloses(eased);
  ExpectCloses(eased.Offset(-1.75));
}

TEST(RouteTest, ClosedRoutesThroughCornersAndARoundaboutReturnToTheStart) {
  const Path route = RouteBuilder({50.0, 0.0})
                         .Corner({200.0, 0.0}, 7.0)
                         .Roundabout({200.0, 150.0}, 14.0, 12.0)  // straight over
                         .Corner({200.0, 300.0}, 7.0)
                         .Corner({0.0, 300.0}, 7.0)
                         .Roundabout({0.0, 150.0}, 14.0, 12.0)  // straight over
                         .Corner({0.0, 0.0}, 7.0)
                         .Close();
  const Rigid2d end = route.At(route.length_m() - 1e-9).T_world_vehicle;
  EXPECT_NEAR((end.translation() - Eigen::Vector2d(50.0, 0.0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(NormalizeAngle(end.yaw_rad()), 0.0, 1e-6);
  // Round the ring the route keeps 14 m from its centre, passing east of it going north (anticlockwise).
  double nearest = 1e9;
  for (double s = 0.0; s < route.length_m(); s += 0.5) {
    const Eigen::Vector2d p = route.At(s).T_world_vehicle.translation();
    nearest = std::min(nearest, (p - Eigen::Vector2d(200.0, 150.0)).norm());
    if (std::abs(p.y() - 150.0) < 0.3 && std::abs(p.x() - 200.0) < 20.0) {
      EXPECT_GT(p.x(), 200.0);
    }
  }
  EXPECT_NEAR(nearest, 14.0, 0.05);
}

TEST(SpeedProfileTest, SamplesIntegrateToDistanceAndDelayShiftsThem) {
  const auto p = SpeedProfile::FromSpeedFunction([](double t) { return t < 10.0 ? 10.0 : std::max(0.0, 10.0 - 2.0 * (t - 10.0)); }, 30.0);
  EXPECT_NEAR(p.DistanceAt(10.0), 100.0, 1e-6);
  EXPECT_NEAR(p.DistanceAt(30.0), 125.0, 1e-3);  // braking from 10 m/s at 2 m/s^2: 25 m
  EXPECT_NEAR(p.SpeedAt(12.0), 6.0, 1e-6);
  EXPECT_NEAR(p.AccelerationAt(12.0), -2.0, 1e-6);
  const auto d = p.Delayed(2.0);
  EXPECT_NEAR(d.DistanceAt(0.0), 0.0, 1e-9);
  EXPECT_NEAR(d.SpeedAt(13.0), p.SpeedAt(11.0), 1e-9);
  EXPECT_NEAR(d.DistanceAt(32.0) - d.DistanceAt(12.0), p.DistanceAt(30.0) - p.DistanceAt(10.0), 1e-6);
}

TEST(SpeedProfileTest, PlanSlowsForBendsWithinTheLimitsAndStopsAtTheEnd) {
  Path p(Rigid2d({0.0, 0.0}, 0.0));
  p.Straight(300.0).Arc(50.0, kPi / 2).Straight(300.0).SetOpen();
  SpeedPlanOptions o;
  o.cruise_mps = 20.0;
  o.max_lateral_accel_mps2 = 2.0;
  const SpeedProfile plan = PlanSpeed(p, 0.0, o, 100.0);
  double v_in_bend = 1e9, last_v = plan.SpeedAt(0.0);
  for (double t = 0.0; t < 100.0; t += 0.05) {
    const double s = plan.DistanceAt(t), v = plan.SpeedAt(t);
    if (s > 305.0 && s < 300.0 + 50.0 * kPi / 2 - 5.0) v_in_bend = std::min(v_in_bend, v);
    EXPECT_LE(v, 20.0 + 1e-9);
    EXPECT_LE((v - last_v) / 0.05, o.max_accel_mps2 + 0.05);
    EXPECT_GE((v - last_v) / 0.05, -o.max_decel_mps2 - 0.05);
    last_v = v;
  }
  EXPECT_NEAR(v_in_bend, 10.0, 0.1);  // sqrt(2 m/s^2 * 50 m)
  EXPECT_NEAR(plan.DistanceAt(100.0), p.length_m(), 0.5);
  EXPECT_NEAR(plan.SpeedAt(100.0), 0.0, 1e-9);
}

}  // namespace
}  // namespace fleetslam::sim
