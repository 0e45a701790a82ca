#include "core/radar/object_tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/math.h"
#include "core/common/time.h"

namespace fleetslam {
namespace {

// A car (3 reflections spread over 3 m) at `center` moving with `velocity`, seen from the origin.
ObjectMeasurement Car(const Eigen::Vector2d& center, const Eigen::Vector2d& velocity) {
  std::vector<Eigen::Vector2d> pts, dirs;
  std::vector<double> radial;
  for (double s : {-1.5, 0.0, 1.5}) {
    const Eigen::Vector2d p = center + Eigen::Vector2d(s, 0.3 * s);
    pts.push_back(p);
    dirs.push_back(p.normalized());
    radial.push_back(velocity.dot(p.normalized()));
  }
  return MakeObjectMeasurement(pts, dirs, radial, 0.1);
}

TEST(ObjectTrackerTest, MeasurementHasCentroidAxisAndExtent) {
  const ObjectMeasurement m = MakeObjectMeasurement({{0, 0}, {4, 0}, {2, 1}}, {}, {}, 0.1);
  EXPECT_NEAR(m.centroid_vehicle_m.x(), 2.0, 1e-12);
  EXPECT_NEAR(m.centroid_vehicle_m.y(), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(std::abs(std::sin(m.heading_vehicle_rad)), 0.0, 1e-9);
  EXPECT_NEAR(m.extent_m.x(), 4.0, 1e-9);
  EXPECT_NEAR(m.extent_m.y(), 1.0, 1e-9);
}

TEST(ObjectTrackerTest, IdIsStableAndVelocityConverges) {
  ObjectTracker tracker{ObjectTrackerOptions{}};
  const Eigen::Vector2d v(-8.0, 3.0);  // crossing, so the Doppler sees both components over time
  uint64_t id = 0;
  DynamicObject last;
  for (int k = 0; k < 10; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector2d c = Eigen::Vector2d(40.0, -10.0) + v * t;
    const auto objects = tracker.Update(SecondsToNanos(t), Rigid2d::Identity(), {Car(c, v)});
    ASSERT_EQ(objects.size(), 1u);
    if (k == 0) id = objects[0].id;
    EXPECT_EQ(objects[0].id, id);
    last = objects[0];
  }
  EXPECT_NEAR(last.velocity_vehicle_mps.x(), v.x(), 0.3);
  EXPECT_NEAR(last.velocity_vehicle_mps.y(), v.y(), 0.5);
  EXPECT_EQ(last.num_updates, 10);
  EXPECT_EQ(tracker.num_tracks(), 1u);
}

// The state covariance comes out in vehicle axes (the vehicle is turned by 90 degrees in the odometry frame): the
// Doppler along the line of sight (vehicle x) pins v_x, not v_y; the position variance starts below the
// measurement's and shrinks.
TEST(ObjectTrackerTest, CovarianceIsTheTracksInVehicleAxes) {
  ObjectTrackerOptions options;
  ObjectTracker tracker{options};
  const Rigid2d T_odom_vehicle({0.0, 0.0}, 0.5 * kPi);
  const Eigen::Vector2d v_odom(0.0, 6.0);  // along the vehicle's x axis
  DynamicObject first, last;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector2d c_odom = Eigen::Vector2d(0.0, 30.0) + v_odom * (0.1 * k);
    const Eigen::Vector2d c_vehicle = T_odom_vehicle.inverse() * c_odom;
    const auto objects =
        tracker.Update(SecondsToNanos(0.1 * k), T_odom_vehicle, {Car(c_vehicle, Eigen::Vector2d(6.0, 0.0))});
    ASSERT_EQ(objects.size(), 1u);
    (k == 0 ? first : last) = objects[0];
  }
  const Eigen::Matrix4d& P = last.covariance;
  EXPECT_TRUE(P.isApprox(P.transpose(), 1e-12));
  const Eigen::Matrix2d P_vv = P.bottomRightCorner<2, 2>();
  EXPECT_TRUE(P_vv.isApprox(last.velocity_covariance, 1e-12));
  const double r_pos = options.position_stddev_m * options.position_stddev_m;
  EXPECT_LT(first.covariance(0, 0), r_pos + 1e-9);  // one measurement: at most its variance
  EXPECT_LT(P(0, 0), first.covariance(0, 0));
  // Along the line of sight (vehicle x) the Doppler pins the velocity; across it stays vaguer.
  EXPECT_LT(P(2, 2), P(3, 3));
}

TEST(ObjectTrackerTest, TwoObjectsKeepTheirIdsWhileTheVehicleMoves) {
  ObjectTracker tracker{ObjectTrackerOptions{}};
  const Eigen::Vector2d va(10.0, 0.0), vb(-10.0, 0.0);  // over ground, world frame
  uint64_t id_a = 0, id_b = 0;
  for (int k = 0; k < 8; ++k) {
    const double t = 0.5 * k;
    // The vehicle drives along +x at 5 m/s while turning slowly; objects are given in its frame.
    const Rigid2d T_odom_vehicle(Eigen::Vector2d(5.0 * t, 0.0), 0.05 * t);
    const Rigid2d T_vehicle_odom = T_odom_vehicle.inverse();
    const Eigen::Vector2d a = T_vehicle_odom * (Eigen::Vector2d(20.0, 3.5) + va * t);
    const Eigen::Vector2d b = T_vehicle_odom * (Eigen::Vector2d(60.0, -3.5) + vb * t);
    const Eigen::Matrix2d R = T_vehicle_odom.rotation();
    const auto objects = tracker.Update(SecondsToNanos(t), T_odom_vehicle, {Car(b, R * vb), Car(a, R * va)});
    ASSERT_EQ(objects.size(), 2u);
    if (k == 0) { id_b = objects[0].id; id_a = objects[1].id; }
    EXPECT_EQ(objects[0].id, id_b) << "cycle " << k;
    EXPECT_EQ(objects[1].id, id_a) << "cycle " << k;
  }
  EXPECT_NE(id_a, id_b);
}

TEST(ObjectTrackerTest, TrackEndsAfterCoastingAndIdsAreNotReused) {
  ObjectTrackerOptions options;
  options.max_coast_s = 1.0;
  ObjectTracker tracker(options);
  const auto first = tracker.Update(0, Rigid2d::Identity(), {Car({20, 0}, {0.0, 5.0})});
  tracker.Update(SecondsToNanos(0.5), Rigid2d::Identity(), {});
  EXPECT_EQ(tracker.num_tracks(), 1u);
  tracker.Update(SecondsToNanos(2.0), Rigid2d::Identity(), {});
  EXPECT_EQ(tracker.num_tracks(), 0u);
  const auto again = tracker.Update(SecondsToNanos(2.5), Rigid2d::Identity(), {Car({20, 0}, {0.0, 5.0})});
  ASSERT_EQ(again.size(), 1u);
  EXPECT_GT(again[0].id, first[0].id);
}

}  // namespace
}  // namespace fleetslam
