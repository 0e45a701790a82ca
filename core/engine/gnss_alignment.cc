#include "core/engine/gnss_alignment.h"

#include <algorithm>
#include <cmath>

#include "core/common/time.h"
#include "core/transform/rigid_alignment.h"

namespace fleetslam {

bool GnssAlignmentOptions::IsValid(std::string* error) const {
  if (min_fixes < 2) {
    *error = "min_fixes: must be >= 2 (two points fix a planar rigid transform)";
    return false;
  }
  if (!(min_baseline_m > 0.0)) {
    *error = "min_baseline_m: must be > 0";
    return false;
  }
  if (!(max_fix_stddev_m > 0.0)) {
    *error = "max_fix_stddev_m: must be > 0";
    return false;
  }
  if (!(max_wait_s >= 0.0)) {
    *error = "max_wait_s: must be >= 0";
    return false;
  }
  if (!(max_first_fix_wait_s >= 0.0 && max_first_fix_wait_s <= max_wait_s)) {
    *error = "max_first_fix_wait_s: must be in [0, max_wait_s]";
    return false;
  }
  if (!(max_rms_residual_m > 0.0)) {
    *error = "max_rms_residual_m: must be > 0";
    return false;
  }
  return true;
}

const char* AlignmentStateName(AlignmentState state) {
  switch (state) {
    case AlignmentState::kWaiting: return "waiting_for_gnss";
    case AlignmentState::kAligned: return "gnss";
    case AlignmentState::kOdometry: return "odometry";
  }
  return "unknown";
}

void GnssAlignment::Observe(int64_t stamp_ns) {
  if (!first_stamp_ns_) first_stamp_ns_ = stamp_ns;
  if (state_ != AlignmentState::kWaiting) return;
  const double waited_s = NanosToSeconds(stamp_ns - *first_stamp_ns_);
  if (!options_.enabled || waited_s > options_.max_wait_s || (!any_fix_ && waited_s > options_.max_first_fix_wait_s)) {
    state_ = AlignmentState::kOdometry;
  }
}

void GnssAlignment::AddFix(int64_t stamp_ns, const Eigen::Vector2d& antenna_world_m, double stddev_m,
                           const Eigen::Vector2d& antenna_odom_m) {
  any_fix_ = true;
  Observe(stamp_ns);
  if (state_ != AlignmentState::kWaiting) return;
  if (!(stddev_m > 0.0) || stddev_m > options_.max_fix_stddev_m || !antenna_world_m.allFinite()) return;
  pairs_.push_back({antenna_world_m, antenna_odom_m, 1.0 / (stddev_m * stddev_m)});
  TryFit();
}

void GnssAlignment::TryFit() {
  if (static_cast<int>(pairs_.size()) < options_.min_fixes) return;
  double baseline_m = 0.0;
  for (const Pair& a : pairs_) {
    for (const Pair& b : pairs_) baseline_m = std::max(baseline_m, (a.odom_m - b.odom_m).norm());
  }
  if (baseline_m < options_.min_baseline_m) return;
  std::vector<Eigen::Vector2d> odom, world;
  std::vector<double> weights;
  for (const Pair& p : pairs_) {
    odom.push_back(p.odom_m);
    world.push_back(p.world_m);
    weights.push_back(p.weight);
  }
  const Rigid2d fit = FitRigid2d(odom, world, weights);
  double w_sum = 0.0;
  for (const Pair& p : pairs_) w_sum += p.weight;
  double sq = 0.0;
  for (const Pair& p : pairs_) sq += p.weight * (fit * p.odom_m - p.world_m).squaredNorm();
  const double rms = std::sqrt(sq / w_sum);
  if (rms > options_.max_rms_residual_m) return;  // keep collecting; the wait limit ends it otherwise
  T_world_odom_ = fit;
  rms_residual_m_ = rms;
  state_ = AlignmentState::kAligned;
}

}  // namespace fleetslam
