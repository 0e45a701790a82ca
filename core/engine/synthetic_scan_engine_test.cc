// The engine with a vehicle that has only a tilted-down point-cloud sensor and wheel speed: the synthetic 2D
// scan (core/pointcloud/synthetic_scan.h) is its only scan, so the grid's wall can only come from it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/math.h"
#include "core/common/time.h"
#include "core/engine/fleet_engine.h"

namespace fleetslam {
namespace {

using namespace std::chrono_literals;
using Kind = AcceptOutcome::Kind;

constexpr double kWallY = 5.0;   // a 3 m high wall on the left, y = 5, along the whole drive
constexpr double kPitchRad = 30.0 * kPi / 180.0;

// 2 m up at the front, pitched down 30 degrees: the scan line meets the ground 3.5 m ahead and the wall
// on the left at heights from 0 to 2 m.
Eigen::Isometry3d Mount() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1.0, 0.0, 2.0);
  T.linear() = Eigen::AngleAxisd(kPitchRad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return T;
}

VehicleDescription CloudOnlyVehicle(bool synthetic) {
  VehicleDescription v;
  v.vehicle_id = "cloud-car";
  PointCloudMount lidar;
  lidar.sensor_id = "tilted";
  lidar.T_vehicle_sensor = Mount();
  lidar.max_range_m = 30.0;
  if (synthetic) {
    SyntheticScanOptions o;
    o.window_scans = 10;
    o.insert_distance_m = 0.05;
    o.normal_radius_m = 0.3;
    lidar.synthetic_scan = o;
  }
  v.rig.point_clouds.push_back(lidar);
  return v;
}

// One sweep (181 beams over 180 degrees) with the vehicle at (x_m, 0), in the sensor frame.
PointCloud Sweep(double x_m) {
  PointCloud c{"tilted", {}, {}};
  const Eigen::Isometry3d T = Mount();
  const Eigen::Vector3d o = Eigen::Vector3d(x_m, 0.0, 0.0) + T.translation();
  for (int i = 0; i <= 180; ++i) {
    const double a = (-90.0 + i) * kPi / 180.0;
    const Eigen::Vector3d u(std::cos(a), std::sin(a), 0.0);
    const Eigen::Vector3d d = T.linear() * u;
    double t = d.z() < 0.0 ? -o.z() / d.z() : std::numeric_limits<double>::infinity();
    if (d.y() > 0.0) {
      const double t_wall = (kWallY - o.y()) / d.y();
      const double z = o.z() + t_wall * d.z();
      if (z >= 0.0 && z <= 3.0) t = std::min(t, t_wall);
    }
    if (t < 30.0) c.points_m.push_back((t * u).cast<float>());
  }
  return c;
}

// Registers the vehicle and drives it at 2 m/s along x for `duration_s`: wheel speed at 50 Hz, a sweep at
// 10 Hz (every 0.2 m); then finishes its trajectory.
void Drive(bool synthetic, double duration_s, FleetEngine* engine) {
  ASSERT_TRUE(engine->RegisterVehicle(CloudOnlyVehicle(synthetic), std::nullopt).ok());
  uint64_t seq = 0;
  for (int k = 0; 0.02 * k <= duration_s + 1e-9; ++k) {
    const double t_s = 1.0 + 0.02 * k;
    ASSERT_EQ(engine->Accept("cloud-car", {++seq, SecondsToNanos(t_s), WheelSpeed{2.0}}).kind, Kind::kAccepted);
    if (k % 5 == 0) {
      ASSERT_EQ(engine->Accept("cloud-car", {++seq, SecondsToNanos(t_s), Sweep(2.0 * (t_s - 1.0))}).kind,
                Kind::kAccepted);
    }
  }
  ASSERT_TRUE(engine->FinishTrajectory("cloud-car", 30s).ok());
}

EngineOptions WithoutGnss() {
  EngineOptions options;
  options.trajectory.alignment.enabled = false;  // no GNSS: the odometry frame is the world frame
  return options;
}

// Occupancy (percent; kUnknownCell when unknown) of the cell at (x, y).
int CellAt(const GridRaster& g, double x, double y) {
  const auto col = static_cast<uint32_t>((x - g.origin_x_m) / g.resolution_m);
  const auto row = static_cast<uint32_t>((y - g.origin_y_m) / g.resolution_m);
  return g.at(col, row);
}

TEST(SyntheticScanEngineTest, AVehicleWithOnlyAPointCloudSensorMapsTheWall) {
  FleetEngine engine(WithoutGnss());
  ASSERT_NO_FATAL_FAILURE(Drive(/*synthetic=*/true, 10.0, &engine));
  // A synthetic scan every 10 sweeps (1 s, 2 m) over 10 s, each a trajectory node.
  const auto trajectory = engine.GetTrajectory("cloud-car");
  ASSERT_TRUE(trajectory.ok());
  EXPECT_EQ(trajectory->size(), 10u);
  const auto raster = engine.GetMap("default", WorldRegion{0.0, -6.0, 24.0, 8.0}, 0.0);
  ASSERT_TRUE(raster.ok()) << raster.status().ToString();
  const GridRaster& map = *raster;
  int wall = 0, wall_known = 0, in_front = 0, in_front_free = 0;
  for (double x = 4.0; x <= 18.0; x += 0.5) {
    // The most occupied cell within a cell of the wall line, the wall's thickness being a cell or two.
    int best = -1;
    for (double dy : {-0.2, 0.0, 0.2}) {
      const int c = CellAt(map, x, kWallY + dy);
      if (c != kUnknownCell) best = std::max(best, c);
    }
    if (best >= 0) ++wall_known;
    if (best > 60) ++wall;
    const int f = CellAt(map, x, 2.5);  // between the vehicle and the wall: traced free
    if (f != kUnknownCell) {
      ++in_front;
      if (f < 40) ++in_front_free;
    }
    // The ground on the right is seen by the sensor but is not vertical: never in the grid.
    EXPECT_EQ(CellAt(map, x, -3.0), kUnknownCell) << x;
  }
  EXPECT_GE(wall, 27) << "of " << wall_known;  // 29 samples
  EXPECT_GE(in_front_free, 27) << "of " << in_front;
}

TEST(SyntheticScanEngineTest, WithoutSyntheticScanOptionsTheCloudsDoNotEnterTheGrid) {
  FleetEngine engine(WithoutGnss());
  ASSERT_NO_FATAL_FAILURE(Drive(/*synthetic=*/false, 2.0, &engine));
  const auto trajectory = engine.GetTrajectory("cloud-car");
  ASSERT_TRUE(trajectory.ok());
  EXPECT_TRUE(trajectory->empty());
  EXPECT_EQ(engine.GetMap("default", std::nullopt, 0.0).status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace fleetslam
