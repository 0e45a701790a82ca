#include "core/pointcloud/synthetic_scan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "core/common/math.h"

namespace fleetslam {
namespace {

// A known scene (world frame = odometry frame, metres) swept by a tilted-down planar scanner (seed 001
// section 3.4: a SICK LMS-151 upper front, tilted down) on a vehicle driving along y = 0 towards +x:
// the ground z = 0; a wall y = 6 (left); a 15 degree ramp on the right, x in [8, 16], y in [-8, -4]
// (only its sloped surface); a parked car on the right, body x in [22, 26.5], y in [-3.5, -1.7], 0.9 m high,
// with a cabin x in [23.2, 25.5], y in [-3.4, -1.8] up to 1.5 m (flat bonnet, roof and boot).
enum class Surface { kNone, kGround, kWall, kRamp, kCarSide, kCarTop };

constexpr double kRampSlopeRad = 15.0 * kPi / 180.0;

struct Box {
  Eigen::Vector3d lo, hi;
};
const Box kBody{{22.0, -3.5, 0.0}, {26.5, -1.7, 0.9}};
const Box kCabin{{23.2, -3.4, 0.9}, {25.5, -1.8, 1.5}};

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  Surface surface = Surface::kNone;
};

void Consider(double t, Surface s, Hit* best) {
  if (t > 1e-6 && t < best->t) *best = {t, s};
}

// Slab intersection; the entry face says side (x or y) or top (z).
void CastBox(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, Hit* best) {
  double t_in = -std::numeric_limits<double>::infinity(), t_out = std::numeric_limits<double>::infinity();
  int axis_in = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return;
      continue;
    }
    double t0 = (b.lo[a] - o[a]) / d[a], t1 = (b.hi[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_in) {
      t_in = t0;
      axis_in = a;
    }
    t_out = std::min(t_out, t1);
  }
  if (t_in <= t_out && axis_in >= 0) Consider(t_in, axis_in == 2 ? Surface::kCarTop : Surface::kCarSide, best);
}

Hit CastScene(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Hit best;
  if (d.z() < 0.0) Consider(-o.z() / d.z(), Surface::kGround, &best);
  if (d.y() > 0.0) {
    const double t = (6.0 - o.y()) / d.y();
    const Eigen::Vector3d p = o + t * d;
    if (p.z() >= 0.0 && p.z() <= 3.0) Consider(t, Surface::kWall, &best);
  }
  {  // the ramp's surface: z = (x - 8) tan(slope)
    const Eigen::Vector3d n(-std::sin(kRampSlopeRad), 0.0, std::cos(kRampSlopeRad));
    const Eigen::Vector3d p0(8.0, 0.0, 0.0);
    const double denom = n.dot(d);
    if (std::abs(denom) > 1e-12) {
      const double t = n.dot(p0 - o) / denom;
      const Eigen::Vector3d p = o + t * d;
      if (p.x() >= 8.0 && p.x() <= 16.0 && p.y() >= -8.0 && p.y() <= -4.0) Consider(t, Surface::kRamp, &best);
    }
  }
  CastBox(kBody, o, d, &best);
  CastBox(kCabin, o, d, &best);
  return best;
}

struct Sweep {
  std::vector<Eigen::Vector3f> points_vehicle_m;
  std::vector<Surface> surfaces;
};

// One sweep of the scanner at (x_m, 0, 0): mounted 2 m up at the vehicle's front, pitched down 25 degrees,
// 271 beams over 270 degrees, 1 cm range noise.
Sweep SweepAt(double x_m, std::mt19937* rng) {
  const Eigen::Vector3d mount(2.0, 0.0, 2.0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(25.0 * kPi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::normal_distribution<double> noise(0.0, 0.01);
  Sweep s;
  for (int i = 0; i <= 270; ++i) {
    const double a = (-135.0 + i) * kPi / 180.0;
    const Eigen::Vector3d d = R * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    const Eigen::Vector3d o(x_m + mount.x(), mount.y(), mount.z());
    const Hit hit = CastScene(o, d);
    if (hit.surface == Surface::kNone || hit.t > 40.0) continue;
    const Eigen::Vector3d p_world = o + (hit.t + noise(*rng)) * d;
    s.points_vehicle_m.push_back((p_world - Eigen::Vector3d(x_m, 0.0, 0.0)).cast<float>());
    s.surfaces.push_back(hit.surface);
  }
  return s;
}

Eigen::Isometry3d PoseAt(double x_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x_m, 0.0, 0.0);
  return T;
}

bool InRect(const Eigen::Vector2d& p, double x0, double x1, double y0, double y1) {
  return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1;
}

// Inside the car's footprint and farther than the normal radius (0.3 m, plus a margin) from every vertical
// face, the body's sides and the cabin's front and back (x = 23.2, 25.5): only the tops project there.
bool InnerTop(const Eigen::Vector2d& p) {
  return InRect(p, 22.0 + 0.35, 26.5 - 0.35, -3.5 + 0.35, -1.7 - 0.35) && std::abs(p.x() - 23.2) > 0.35 &&
         std::abs(p.x() - 25.5) > 0.35;
}

// Drives the scene from x = 0 to 21 m (the car ahead on the right stays in view) and returns the
// synthetic scan at the end in world coordinates (the vehicle's heading is +x), with the true hit counts
// per surface in the height band.
struct SceneResult {
  std::vector<Eigen::Vector2d> scan_world;
  int wall = 0, ramp = 0, car_side = 0, car_top_inner = 0, ground = 0;
  SyntheticScanCounts counts;
};

SceneResult DriveScene(const SyntheticScanOptions& options) {
  auto scanner = SyntheticScanner::Create(options);
  EXPECT_TRUE(scanner.ok()) << scanner.status().message();
  std::mt19937 rng(7);
  SceneResult r;
  double x = 0.0;
  for (; x <= 21.0 + 1e-9; x += 0.1) {
    const Sweep s = SweepAt(x, &rng);
    for (std::size_t i = 0; i < s.surfaces.size(); ++i) {
      const Eigen::Vector3f& p = s.points_vehicle_m[i];
      if (p.z() < options.min_height_m || p.z() > options.max_height_m) continue;
      const Eigen::Vector2d w(p.x() + x, p.y());
      switch (s.surfaces[i]) {
        case Surface::kWall: ++r.wall; break;
        case Surface::kRamp: ++r.ramp; break;
        case Surface::kCarSide: ++r.car_side; break;
        case Surface::kCarTop:
          // A top's points near its edges see the sides within the normal radius: only the inner ones count.
          if (InnerTop(w)) ++r.car_top_inner;
          break;
        case Surface::kGround: ++r.ground; break;
        case Surface::kNone: break;
      }
    }
    scanner->AddCloud(0, PoseAt(x), s.points_vehicle_m);
  }
  x -= 0.1;
  for (const Eigen::Vector2d& q : scanner->Scan(PoseAt(x))) r.scan_world.push_back(q + Eigen::Vector2d(x, 0.0));
  r.counts = scanner->counts();
  return r;
}

SyntheticScanOptions SceneOptions() {
  SyntheticScanOptions o;
  o.window_scans = 1000;      // the whole drive: every point classified is in the final scan
  o.insert_distance_m = 0.05;
  o.normal_radius_m = 0.3;
  o.max_abs_normal_z = 0.5;   // seed 001 section 3.2.2
  o.min_height_m = -0.5;      // the ground is classified by its normal here, not cut by height
  o.max_height_m = 4.0;
  o.max_range_m = 50.0;
  return o;
}

TEST(SyntheticScanTest, KeepsTheWallAndTheCarsSidesDropsTheRampTheRoofAndTheGround) {
  const SceneResult r = DriveScene(SceneOptions());
  ASSERT_GT(r.wall, 500);
  ASSERT_GT(r.ramp, 500);
  ASSERT_GT(r.car_side, 100);
  ASSERT_GT(r.car_top_inner, 20);
  ASSERT_GT(r.ground, 5000);
  int wall = 0, ramp = 0, car_side = 0, car_top_inner = 0, ground = 0;
  for (const Eigen::Vector2d& p : r.scan_world) {
    if (std::abs(p.y() - 6.0) < 0.1) {
      ++wall;
    } else if (InRect(p, 8.0, 16.0, -8.0, -4.0)) {
      ++ramp;
    } else if (InnerTop(p)) {
      ++car_top_inner;  // the faces project onto their lines, the tops between them
    } else if (InRect(p, 21.9, 26.6, -3.6, -1.6)) {
      ++car_side;
    } else if (!InRect(p, 21.6, 26.9, -3.9, -1.3) && std::abs(p.y() - 6.0) > 0.35) {
      ++ground;  // away from every vertical surface (whose foot has mixed normals within the radius)
    }
  }
  EXPECT_GT(wall, 0.9 * r.wall) << wall << " of " << r.wall;
  EXPECT_GT(car_side, 0.8 * r.car_side) << car_side << " of " << r.car_side;
  EXPECT_LT(ramp, 0.01 * r.ramp) << ramp << " of " << r.ramp;
  EXPECT_EQ(car_top_inner, 0) << "of " << r.car_top_inner;
  EXPECT_LT(ground, 0.002 * r.ground) << ground << " of " << r.ground;
  // Eq. 5: each point classified once, when its cloud was new.
  EXPECT_EQ(r.counts.clouds_inserted, r.counts.clouds_in);
  EXPECT_EQ(r.counts.points_vertical, r.scan_world.size());
}

TEST(SyntheticScanTest, TheHeightBandCutsTheGroundBeforeClassification) {
  SyntheticScanOptions o = SceneOptions();
  o.min_height_m = 0.2;
  const SceneResult r = DriveScene(o);
  EXPECT_EQ(r.ground, 0);
  for (const Eigen::Vector2d& p : r.scan_world) EXPECT_FALSE(InRect(p, 8.5, 15.5, -7.5, -4.5)) << p.transpose();
}

TEST(SyntheticScanTest, InsertsEveryBetaMetresAndKeepsWScans) {
  SyntheticScanOptions o;
  o.window_scans = 3;
  o.insert_distance_m = 0.5;
  o.normal_radius_m = 0.5;
  o.min_height_m = -1.0;
  auto scanner = SyntheticScanner::Create(o);
  ASSERT_TRUE(scanner.ok());
  // A vertical plane x = 5 (in the odometry frame) sampled on a grid: every point is vertical.
  auto wall_cloud = [](double vehicle_x_m) {
    std::vector<Eigen::Vector3f> c;
    for (int i = -10; i <= 10; ++i) {
      for (int k = 0; k <= 10; ++k) c.emplace_back(5.0 - vehicle_x_m, 0.1 * i, 0.1 * k);
    }
    return c;
  };
  EXPECT_TRUE(scanner->AddCloud(0, PoseAt(0.0), wall_cloud(0.0)));
  EXPECT_FALSE(scanner->AddCloud(1, PoseAt(0.3), wall_cloud(0.3)));  // < beta from the last inserted
  EXPECT_TRUE(scanner->AddCloud(2, PoseAt(0.5), wall_cloud(0.5)));
  EXPECT_TRUE(scanner->AddCloud(3, PoseAt(1.0), wall_cloud(1.0)));
  EXPECT_TRUE(scanner->AddCloud(4, PoseAt(1.5), wall_cloud(1.5)));
  EXPECT_EQ(scanner->window_size(), 3u);
  EXPECT_EQ(scanner->counts().clouds_in, 5u);
  EXPECT_EQ(scanner->counts().clouds_inserted, 4u);
  // In the frame of the vehicle at x = 1.5 the wall lies at x = 3.5; three clouds of 231 points.
  const std::vector<Eigen::Vector2d> scan = scanner->Scan(PoseAt(1.5));
  ASSERT_EQ(scan.size(), 3u * 231u);
  for (const Eigen::Vector2d& p : scan) EXPECT_NEAR(p.x(), 3.5, 1e-5);
}

TEST(SyntheticScanTest, AngleBinsKeepTheNearestPointOfEachBin) {
  SyntheticScanOptions o;
  o.window_scans = 1;
  o.normal_radius_m = 0.5;
  o.min_height_m = -1.0;
  o.angle_bins = 8;  // 45 degrees each
  auto scanner = SyntheticScanner::Create(o);
  ASSERT_TRUE(scanner.ok());
  // Two parallel vertical planes straight ahead at x = 4 and x = 8, both within the bin around 0 degrees
  // (bin 4 of 8 covers [0, 45) degrees): only the nearer survives.
  std::vector<Eigen::Vector3f> c;
  for (double x : {4.0, 8.0}) {
    for (int i = 0; i <= 10; ++i) {
      for (int k = 0; k <= 10; ++k) c.emplace_back(x, 0.05 + 0.1 * i, 0.1 * k);
    }
  }
  ASSERT_TRUE(scanner->AddCloud(0, PoseAt(0.0), c));
  const std::vector<Eigen::Vector2d> scan = scanner->Scan(PoseAt(0.0));
  ASSERT_EQ(scan.size(), 1u);
  EXPECT_NEAR(scan[0].x(), 4.0, 1e-5);
  EXPECT_NEAR(scan[0].y(), 0.05, 1e-5);
}

TEST(SyntheticScanTest, InvalidOptionsAreRefusedByName) {
  SyntheticScanOptions o;
  o.max_abs_normal_z = 1.5;
  auto scanner = SyntheticScanner::Create(o);
  ASSERT_FALSE(scanner.ok());
  EXPECT_NE(scanner.status().message().find("synthetic_scan.max_abs_normal_z"), std::string::npos)
      << scanner.status().message();
}

}  // namespace
}  // namespace fleetslam
