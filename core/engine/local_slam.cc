#include "core/engine/local_slam.h"

#include <algorithm>
#include <cmath>

#include "core/common/math.h"

namespace fleetslam {

bool LocalSlamOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& e) {
    *error = e;
    return false;
  };
  if (cycles_per_scan < 1) return fail("cycles_per_scan: must be >= 1");
  if (min_points < 3) return fail("min_points: must be >= 3");
  if (!(max_range_m > 0.0)) return fail("max_range_m: must be > 0");
  if (!(resolution_m > 0.0)) return fail("resolution_m: must be > 0");
  if (!(smoothing_sigma_m >= 0.0)) return fail("smoothing_sigma_m: must be >= 0");
  if (!(min_mean_probability >= 0.0 && min_mean_probability <= 1.0)) return fail("min_mean_probability: must be in [0, 1]");
  if (!(max_correction_m > 0.0)) return fail("max_correction_m: must be > 0");
  if (!(max_correction_rad > 0.0)) return fail("max_correction_rad: must be > 0");
  std::string e;
  if (!ceres.IsValid(&e)) return fail("ceres." + e);
  return true;
}

StatusOr<std::unique_ptr<LocalSlam>> LocalSlam::Create(const LocalSlamOptions& options,
                                                       const RayInsertionOptions& insertion) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("local_slam." + error);
  auto matcher = CeresScanMatcher::Create(options.ceres);
  FLEETSLAM_RETURN_IF_ERROR(matcher.status());
  return std::unique_ptr<LocalSlam>(new LocalSlam(options, insertion, std::move(*matcher)));
}

LocalSlam::LocalSlam(const LocalSlamOptions& options, const RayInsertionOptions& insertion,
                     std::unique_ptr<CeresScanMatcher> matcher)
    : options_(options),
      insertion_(insertion),
      matcher_(std::move(matcher)),
      map_([&] {
        ProbabilityGridOptions g;
        g.resolution_m = options.resolution_m;
        return g;
      }()) {}

const Rigid2d& LocalSlam::AddCycle(const Rigid2d& T_odom_vehicle, const std::vector<Ray>& rays_vehicle) {
  if (!options_.enabled) return T_local_odom_;
  pending_.push_back({T_odom_vehicle, rays_vehicle});
  if (static_cast<int>(pending_.size()) >= options_.cycles_per_scan) MatchAndInsert();
  return T_local_odom_;
}

void LocalSlam::MatchAndInsert() {
  ++counters_.scans;
  // The scan: every pending cycle's points in the newest cycle's vehicle frame (EKF relative motion).
  const Rigid2d T_odom_newest = pending_.back().T_odom_vehicle;
  const Rigid2d T_newest_odom = T_odom_newest.inverse();
  ScanPointCloud scan;
  std::vector<Ray> rays_newest;
  for (const Cycle& c : pending_) {
    const Rigid2d T_newest_cycle = T_newest_odom * c.T_odom_vehicle;
    for (const Ray& r : c.rays_vehicle) {
      Ray moved = r;
      moved.origin_world_m = T_newest_cycle * r.origin_world_m;
      moved.hit_world_m = T_newest_cycle * r.hit_world_m;
      rays_newest.push_back(moved);
      if ((r.hit_world_m - r.origin_world_m).norm() <= options_.max_range_m) scan.points_scan_m.push_back(moved.hit_world_m);
    }
  }
  pending_.clear();
  const Rigid2d guess = T_local_odom_ * T_odom_newest;
  Rigid2d T_local_newest = guess;
  if (static_cast<int>(scan.points_scan_m.size()) < options_.min_points) {
    ++counters_.too_few_points;
  } else if (map_.KnownBounds()) {
    // The local map around the scan at the guess, with a margin for the correction.
    Eigen::Vector2d lo = guess * scan.points_scan_m.front(), hi = lo;
    for (const Eigen::Vector2d& p : scan.points_scan_m) {
      const Eigen::Vector2d q = guess * p;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const Eigen::Vector2d margin = Eigen::Vector2d::Constant(options_.max_correction_m + 3.0 * options_.smoothing_sigma_m);
    ScanMatchGridOptions grid_options;
    grid_options.smoothing_sigma_m = options_.smoothing_sigma_m;
    const auto grid = ScanMatchGrid::FromProbabilityGrid(map_, CellBounds{map_.CellOf(lo - margin), map_.CellOf(hi + margin)},
                                                         grid_options);
    const auto match = grid.ok() ? matcher_->Match(*grid, scan, guess) : StatusOr<CeresMatch>(grid.status());
    const bool accepted =
        match.ok() && match->converged && match->mean_probability >= options_.min_mean_probability &&
        (match->T_grid_scan.translation() - guess.translation()).norm() <= options_.max_correction_m &&
        std::abs(NormalizeAngle(match->T_grid_scan.yaw_rad() - guess.yaw_rad())) <= options_.max_correction_rad;
    if (accepted) {
      ++counters_.matched;
      T_local_newest = match->T_grid_scan;
      T_local_odom_ = T_local_newest * T_newest_odom;
    } else {
      ++counters_.rejected;
    }
  }
  for (Ray& r : rays_newest) {
    r.origin_world_m = T_local_newest * r.origin_world_m;
    r.hit_world_m = T_local_newest * r.hit_world_m;
  }
  InsertRays(rays_newest, insertion_, &map_);
}

}  // namespace fleetslam
