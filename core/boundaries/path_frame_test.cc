#include "core/boundaries/path_frame.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fleetslam {
namespace {

TEST(PathFrameTest, StraightPathIsTheVehicleFrame) {
  const PathFrame f({{-10.0, 0.0}, {0.0, 0.0}, {10.0, 0.0}}, 1);
  const auto sd = f.ToPath({3.0, 2.0});
  ASSERT_TRUE(sd);
  EXPECT_NEAR(sd->x(), 3.0, 1e-12);
  EXPECT_NEAR(sd->y(), 2.0, 1e-12);
  EXPECT_NEAR(f.ToPath({-4.0, -1.5})->y(), -1.5, 1e-12);
  EXPECT_FALSE(f.ToPath({12.0, 0.0}));
  EXPECT_TRUE(f.ToWorld(3.0, 2.0).isApprox(Eigen::Vector2d(3.0, 2.0)));
}

TEST(PathFrameTest, ArcAheadFollowsTheBendAndRoundTrips) {
  // Vehicle at the origin heading +x on a left bend of radius 50 m.
  const double k = 1.0 / 50.0;
  std::vector<Eigen::Vector3d> poses;
  for (double s = -30.0; s <= 0.0; s += 0.5) poses.emplace_back(std::sin(k * s) / k, (1 - std::cos(k * s)) / k, k * s);
  const auto f = MakePathFrame(poses, k, 30.0, 30.0, 1.0);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->s_min(), -30.0, 1.0);
  EXPECT_NEAR(f->s_max(), 30.0, 0.1);
  // A point 3 m outside the bend (right of the path), 20 m ahead along the arc.
  const double s = 20.0, r_out = 50.0 + 3.0;
  const Eigen::Vector2d p(std::sin(k * s) * r_out, 50.0 - std::cos(k * s) * r_out);
  const auto sd = f->ToPath(p);
  ASSERT_TRUE(sd);
  EXPECT_NEAR(sd->x(), 20.0, 0.05);
  EXPECT_NEAR(sd->y(), -3.0, 0.01);
  // Outside a bend, points between two segments' normals map to their vertex: the round trip is exact to
  // about |d| times the heading change per path step (3 m x 0.02 rad / 2).
  EXPECT_LT((f->ToWorld(sd->x(), sd->y()) - p).norm(), 0.05);
}

TEST(PathFrameTest, AShortPathIsContinuedStraightBack) {
  // 6 m driven along a line at 30 deg (the first frames of a drive): the frame still reaches 30 m back, along
  // the oldest heading, so what the grid holds behind the vehicle is in its window.
  const double yaw = M_PI / 6;
  const Eigen::Vector2d u(std::cos(yaw), std::sin(yaw)), n(-u.y(), u.x());
  std::vector<Eigen::Vector3d> poses;
  for (double s = -6.0; s <= 0.0; s += 0.5) poses.emplace_back(s * u.x(), s * u.y(), yaw);
  const auto f = MakePathFrame(poses, 0.0, 30.0, 30.0, 2.0);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->s_min(), -30.0, 2.0);
  const auto sd = f->ToPath(-20.0 * u + 4.0 * n);
  ASSERT_TRUE(sd);
  EXPECT_NEAR(sd->x(), -20.0, 1e-9);
  EXPECT_NEAR(sd->y(), 4.0, 1e-9);
}

}  // namespace
}  // namespace fleetslam
