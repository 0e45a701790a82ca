// Test helper: synthetic worlds (walls and poles as dense point sets), their occupancy grids built with the
// project's ray insertion, and scans sampled from them at a known pose with noise and outliers.
// Not part of the library.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "core/mapping/probability_grid.h"
#include "core/mapping/ray_insertion.h"
#include "core/scan_matching/scan_match_grid.h"
#include "core/scan_matching/scan_point_cloud.h"
#include "core/transform/rigid2.h"

namespace fleetslam {
namespace testing {

struct Pole {
  Eigen::Vector2d center_m;
  double radius_m;
};

struct SyntheticWorld {
  std::vector<Eigen::Vector2d> points_world_m;  // dense samples of every surface
  std::vector<Pole> poles;
  std::vector<Eigen::Vector2d> sensor_origins_world_m;  // where the grid's rays start
};

inline void AddSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double spacing_m,
                       std::vector<Eigen::Vector2d>* points) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing_m)));
  for (int i = 0; i <= n; ++i) points->push_back(a + (b - a) * (static_cast<double>(i) / n));
}

inline void AddPole(const Pole& pole, double spacing_m, SyntheticWorld* world) {
  const int n = std::max(8, static_cast<int>(std::ceil(2.0 * 3.14159265358979 * pole.radius_m / spacing_m)));
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / n;
    world->points_world_m.push_back(pole.center_m + pole.radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  world->poles.push_back(pole);
}

// A 40 m x 24 m room (walls at x = 0, 40 and y = 0, 24) with asymmetrically placed poles.
inline SyntheticWorld RoomWorld(double spacing_m = 0.05) {
  SyntheticWorld w;
  const Eigen::Vector2d c00(0, 0), c10(40, 0), c11(40, 24), c01(0, 24);
  AddSegment(c00, c10, spacing_m, &w.points_world_m);
  AddSegment(c10, c11, spacing_m, &w.points_world_m);
  AddSegment(c11, c01, spacing_m, &w.points_world_m);
  AddSegment(c01, c00, spacing_m, &w.points_world_m);
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(8, 6), Eigen::Vector2d(15, 17), Eigen::Vector2d(27, 9),
                                   Eigen::Vector2d(33, 19), Eigen::Vector2d(20, 4), Eigen::Vector2d(5, 18)}) {
    AddPole({c, 0.3}, spacing_m, &w);
  }
  w.sensor_origins_world_m = {{12, 12}, {28, 12}, {20, 20}, {20, 8}};
  return w;
}

// Two parallel walls along x (y = -3 and y = +3) from x = -100 to 100: nothing fixes x.
inline SyntheticWorld CorridorWorld(double spacing_m = 0.05) {
  SyntheticWorld w;
  AddSegment({-100, -3}, {100, -3}, spacing_m, &w.points_world_m);
  AddSegment({-100, 3}, {100, 3}, spacing_m, &w.points_world_m);
  for (double x = -90; x <= 90; x += 10) w.sensor_origins_world_m.push_back({x, 0});
  return w;
}

inline bool Occluded(const SyntheticWorld& w, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  for (const Pole& pole : w.poles) {
    if ((to - pole.center_m).norm() < pole.radius_m + 1e-6) continue;  // the point is on this pole
    const Eigen::Vector2d d = to - from;
    const double t = std::clamp((pole.center_m - from).dot(d) / d.squaredNorm(), 0.0, 1.0);
    if ((from + t * d - pole.center_m).norm() < pole.radius_m) return true;
  }
  return false;
}

// The world's occupancy grid from rays of every sensor origin to every visible point within max_range_m.
inline ProbabilityGrid BuildGrid(const SyntheticWorld& w, double resolution_m, double max_range_m = 60.0) {
  ProbabilityGridOptions o;
  o.resolution_m = resolution_m;
  ProbabilityGrid grid(o);
  RayInsertionOptions ray_options;
  ray_options.min_range_sigma_m = resolution_m;
  std::vector<Ray> rays;
  for (const Eigen::Vector2d& origin : w.sensor_origins_world_m) {
    for (const Eigen::Vector2d& p : w.points_world_m) {
      if ((p - origin).norm() > max_range_m || Occluded(w, origin, p)) continue;
      rays.push_back({origin, p, 0.0});
    }
  }
  (void)InsertRays(rays, ray_options, &grid);
  return grid;
}

inline ScanMatchGrid MatchGridOf(const ProbabilityGrid& grid, double smoothing_sigma_m = 0.0) {
  ScanMatchGridOptions o;
  o.smoothing_sigma_m = smoothing_sigma_m;
  return ScanMatchGrid::FromProbabilityGrid(grid, std::nullopt, o).value();
}

struct ScanNoise {
  double sigma_m = 0.0;           // isotropic Gaussian noise per point
  double outlier_fraction = 0.0;  // replaced by uniform points in the sensor's range
};

// `num_points` surface points within max_range_m of the scan pose (drawn without replacement while possible),
// in the scan frame.
inline ScanPointCloud SampleScan(const SyntheticWorld& w, const Rigid2d& T_world_scan, int num_points,
                                 double max_range_m, const ScanNoise& noise, std::mt19937* rng) {
  std::vector<Eigen::Vector2d> visible;
  for (const Eigen::Vector2d& p : w.points_world_m) {
    if ((p - T_world_scan.translation()).norm() <= max_range_m) visible.push_back(p);
  }
  std::shuffle(visible.begin(), visible.end(), *rng);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const Rigid2d T_scan_world = T_world_scan.inverse();
  ScanPointCloud scan;
  for (int i = 0; i < num_points && !visible.empty(); ++i) {
    Eigen::Vector2d p_scan = T_scan_world * visible[static_cast<std::size_t>(i) % visible.size()];
    if (uniform(*rng) < noise.outlier_fraction) {
      const double r = max_range_m * std::sqrt(uniform(*rng));
      const double a = 2.0 * 3.14159265358979 * uniform(*rng);
      p_scan = r * Eigen::Vector2d(std::cos(a), std::sin(a));
    } else {
      p_scan += noise.sigma_m * Eigen::Vector2d(gauss(*rng), gauss(*rng));
    }
    scan.points_scan_m.push_back(p_scan);
  }
  return scan;
}

}  // namespace testing
}  // namespace fleetslam
