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
  if (!(other_insertion_covariance_scale >= 0.0) || !std::isfinite(other_insertion_covariance_scale)) {
    return fail("other_insertion_covariance_scale: must be >= 0");
  }
  for (const auto& [name, v] : {std::pair<const char*, double>{"recovery_linear_window_m", recovery_linear_window_m},
                                {"recovery_angular_window_rad", recovery_angular_window_rad},
                                {"recovery_angular_window_rad_per_s", recovery_angular_window_rad_per_s}}) {
    if (!(v >= 0.0) || !std::isfinite(v)) return fail(std::string(name) + ": must be >= 0");
  }
  if (!(recovery_max_angular_window_rad >= 0.0 && recovery_max_angular_window_rad <= kPi)) {
    return fail("recovery_max_angular_window_rad: must be in [0, pi]");
  }
  if (scans_per_submap < 2 || scans_per_submap % 2 != 0) return fail("scans_per_submap: must be even and >= 2");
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
      submaps_([&] {
        SubmapOptions s;
        s.scans_per_submap = options.scans_per_submap;
        s.grid.resolution_m = options.resolution_m;
        return s;
      }()) {}

std::optional<LocalSlamNode> LocalSlam::AddCycle(int64_t stamp_ns, const Rigid2d& T_odom_vehicle,
                                                 const std::vector<Ray>& rays_vehicle, bool completes_scan) {
  if (!options_.enabled) return std::nullopt;
  pending_.push_back({stamp_ns, T_odom_vehicle, rays_vehicle});
  if (!completes_scan && static_cast<int>(pending_.size()) < options_.cycles_per_scan) return std::nullopt;
  return MatchAndInsert();
}

std::optional<LocalSlamNode> LocalSlam::Flush() {
  if (!options_.enabled || pending_.empty()) return std::nullopt;
  return MatchAndInsert();
}

std::vector<std::shared_ptr<const Submap2d>> LocalSlam::FinishSubmaps() {
  if (!options_.enabled) return {};
  return submaps_.FinishAll();
}

std::optional<LocalSlam::Recovery> LocalSlam::Recover(const ProbabilityGrid& map, const ScanPointCloud& scan,
                                                       const Rigid2d& guess_submap, int64_t stamp_ns) const {
  const double since_s =
      last_matched_ns_ > 0 ? std::max(0.0, static_cast<double>(stamp_ns - last_matched_ns_) * 1e-9) : 0.0;
  // Only when the odometry may have turned further than the Ceres gate allows: otherwise a refused match is
  // not the guess's fault, and a wide search would only find a wrong pose in a symmetric place. (A rate of 0
  // never gets here: that is "no recovery".)
  if (options_.recovery_angular_window_rad_per_s * since_s <= options_.max_correction_rad) return std::nullopt;
  CorrelativeScanMatcherOptions search;
  search.linear_search_window_m = options_.recovery_linear_window_m;
  search.angular_search_window_rad =
      std::min(options_.recovery_max_angular_window_rad,
               options_.recovery_angular_window_rad + options_.recovery_angular_window_rad_per_s * since_s);
  if (search.linear_search_window_m <= 0.0 && search.angular_search_window_rad <= 0.0) return std::nullopt;
  // The submap around the guess, wide enough for the scan turned anywhere in the window.
  double reach_m = 0.0;
  for (const Eigen::Vector2d& p : scan.points_scan_m) reach_m = std::max(reach_m, p.norm());
  const Eigen::Vector2d margin =
      Eigen::Vector2d::Constant(reach_m + search.linear_search_window_m + 3.0 * options_.smoothing_sigma_m);
  ScanMatchGridOptions grid_options;
  grid_options.smoothing_sigma_m = options_.smoothing_sigma_m;
  const Eigen::Vector2d at = guess_submap.translation();
  const auto grid =
      ScanMatchGrid::FromProbabilityGrid(map, CellBounds{map.CellOf(at - margin), map.CellOf(at + margin)}, grid_options);
  if (!grid.ok()) return std::nullopt;
  auto matcher = CorrelativeScanMatcher::Create(*grid, search);
  if (!matcher.ok()) return std::nullopt;
  const auto found = (*matcher)->Match(scan, guess_submap);
  if (!found.ok()) return std::nullopt;
  return Recovery{found->T_grid_scan, matcher_->Match(*grid, scan, found->T_grid_scan)};
}

LocalSlamNode LocalSlam::MatchAndInsert() {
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
      moved.origin_m = T_newest_cycle * r.origin_m;
      moved.hit_m = T_newest_cycle * r.hit_m;
      rays_newest.push_back(moved);
      if ((r.hit_m - r.origin_m).norm() <= options_.max_range_m) scan.points_scan_m.push_back(moved.hit_m);
    }
  }
  LocalSlamNode node;
  node.index = next_node_index_++;
  node.stamp_ns = pending_.back().stamp_ns;
  pending_.clear();
  const Rigid2d guess = T_local_odom_ * T_odom_newest;
  Rigid2d T_local_newest = guess;
  const Submap2d* target = submaps_.matching_submap();
  std::optional<Eigen::Matrix3d> match_covariance;
  if (static_cast<int>(scan.points_scan_m.size()) < options_.min_points) {
    ++counters_.too_few_points;
  } else if (target && target->grid().KnownBounds()) {
    // The matching submap around the scan at the guess (submap frame), with a margin for the correction.
    const ProbabilityGrid& map = target->grid();
    const Rigid2d T_submap_local = target->T_local_submap().inverse();
    const Rigid2d guess_submap = T_submap_local * guess;
    Eigen::Vector2d lo = guess_submap * scan.points_scan_m.front(), hi = lo;
    for (const Eigen::Vector2d& p : scan.points_scan_m) {
      const Eigen::Vector2d q = guess_submap * p;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const Eigen::Vector2d margin = Eigen::Vector2d::Constant(options_.max_correction_m + 3.0 * options_.smoothing_sigma_m);
    ScanMatchGridOptions grid_options;
    grid_options.smoothing_sigma_m = options_.smoothing_sigma_m;
    const auto grid = ScanMatchGrid::FromProbabilityGrid(map, CellBounds{map.CellOf(lo - margin), map.CellOf(hi + margin)},
                                                         grid_options);
    const auto match = grid.ok() ? matcher_->Match(*grid, scan, guess_submap) : StatusOr<CeresMatch>(grid.status());
    const auto acceptable = [&](const StatusOr<CeresMatch>& m, const Rigid2d& from) {
      return m.ok() && m->converged && m->mean_probability >= options_.min_mean_probability &&
             (m->T_grid_scan.translation() - from.translation()).norm() <= options_.max_correction_m &&
             std::abs(NormalizeAngle(m->T_grid_scan.yaw_rad() - from.yaw_rad())) <= options_.max_correction_rad;
    };
    std::optional<CeresMatch> accepted;
    if (acceptable(match, guess_submap)) {
      accepted = *match;
    } else if (const auto recovered = Recover(map, scan, guess_submap, node.stamp_ns);
               recovered && acceptable(recovered->refined, recovered->searched)) {
      accepted = *recovered->refined;
      ++counters_.recovered;
    }
    if (accepted) {
      node.match_probability = accepted->mean_probability;
    } else if (match.ok()) {
      node.match_probability = match->mean_probability;
    }
    if (accepted) {
      last_matched_ns_ = node.stamp_ns;
      ++counters_.matched;
      const double p = accepted->mean_probability;
      counters_.mean_match_probability += (p - counters_.mean_match_probability) / static_cast<double>(counters_.matched);
      counters_.min_match_probability = counters_.matched == 1 ? p : std::min(counters_.min_match_probability, p);
      T_local_newest = target->T_local_submap() * accepted->T_grid_scan;
      T_local_odom_ = T_local_newest * T_newest_odom;
      match_covariance = accepted->covariance;
    } else {
      ++counters_.rejected;
    }
  }
  const int matched_index = target ? target->index() : -1;
  node.T_local_node = T_local_newest;
  node.matched = match_covariance.has_value();
  node.rays_node = std::make_shared<const std::vector<Ray>>(rays_newest);
  node.scan_node = std::move(scan);
  for (Ray& r : rays_newest) {
    r.origin_m = T_local_newest * r.origin_m;
    r.hit_m = T_local_newest * r.hit_m;
  }
  ActiveSubmaps2d::Insertion insertion = submaps_.InsertScan(T_local_newest, rays_newest, insertion_);
  for (const auto& submap : insertion.inserted_into) {
    LocalSlamNode::Insertion i;
    i.submap_index = submap->index();
    i.T_submap_node = submap->T_local_submap().inverse() * T_local_newest;
    const bool other = submap->index() != matched_index;
    if (match_covariance && (!other || options_.other_insertion_covariance_scale > 0.0)) {
      // From the matched submap's frame to this one's: x, y rotate by their relative yaw, the yaw is the same.
      const double yaw_rad = other ? (submap->T_local_submap().inverse() * target->T_local_submap()).yaw_rad() : 0.0;
      Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
      J.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(yaw_rad).toRotationMatrix();
      i.covariance = J * *match_covariance * J.transpose() * (other ? options_.other_insertion_covariance_scale : 1.0);
    }
    node.insertions.push_back(i);
  }
  if (insertion.started) node.started.push_back(insertion.started);
  node.finished = std::move(insertion.finished);
  return node;
}

}  // namespace fleetslam
