#include "core/eval/trajectory_metrics.h"

#include "core/transform/rigid_alignment.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/common/math.h"
#include "core/common/time.h"

namespace fleetslam {
namespace {

// Relative pose error of the pair (i, j): (ref_i^-1 ref_j)^-1 (est_i^-1 est_j).
Rigid2d RelativeError(const Rigid2d& ref_i, const Rigid2d& ref_j, const Rigid2d& est_i, const Rigid2d& est_j) {
  return (ref_i.inverse() * ref_j).inverse() * (est_i.inverse() * est_j);
}

struct SegmentErrors {
  double sum_translation_ratio = 0.0;   // sum over segments of |translation error| / length
  double sum_rotation_rad_per_m = 0.0;  // sum over segments of |rotation error| / length
  std::size_t segments = 0;
};

// KITTI's segments of `length_m` along the reference (dist: distance along it at each pose), from every 10th
// start pose as the devkit does, to the first pose at least `length_m` further.
SegmentErrors SegmentErrorsOver(const std::vector<Rigid2d>& ref_at, const std::vector<Rigid2d>& est_at,
                                const std::vector<double>& dist, double length_m) {
  SegmentErrors e;
  std::size_t k = 0;
  for (std::size_t i = 0; i < ref_at.size(); i += 10) {
    k = std::max(k, i);
    while (k < ref_at.size() && dist[k] < dist[i] + length_m) ++k;
    if (k >= ref_at.size()) break;
    const Rigid2d err = RelativeError(ref_at[i], ref_at[k], est_at[i], est_at[k]);
    e.sum_translation_ratio += err.translation().norm() / length_m;
    e.sum_rotation_rad_per_m += std::abs(err.yaw_rad()) / length_m;
    ++e.segments;
  }
  return e;
}

}  // namespace

std::optional<Rigid2d> InterpolatePose(const std::vector<StampedPose2d>& t, int64_t stamp_ns, double max_gap_s) {
  if (t.empty() || stamp_ns < t.front().stamp_ns || stamp_ns > t.back().stamp_ns) return std::nullopt;
  const auto it = std::lower_bound(t.begin(), t.end(), stamp_ns,
                                   [](const StampedPose2d& p, int64_t s) { return p.stamp_ns < s; });
  if (it->stamp_ns == stamp_ns) return it->T_world_vehicle;
  const auto& b = *it;
  const auto& a = *(it - 1);
  if (NanosToSeconds(b.stamp_ns - a.stamp_ns) > max_gap_s) return std::nullopt;
  const double f = static_cast<double>(stamp_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  const Eigen::Vector2d p = (1.0 - f) * a.T_world_vehicle.translation() + f * b.T_world_vehicle.translation();
  const double dyaw = NormalizeAngle(b.T_world_vehicle.yaw_rad() - a.T_world_vehicle.yaw_rad());
  return Rigid2d(p, a.T_world_vehicle.yaw_rad() + f * dyaw);
}

StatusOr<MapRelativeError> EvaluateMapRelative(const std::vector<StampedPose2d>& reference,
                                               const std::vector<StampedPose2d>& estimate,
                                               const std::vector<StampedPose2d>& map_reference,
                                               const std::vector<StampedPose2d>& map_estimate,
                                               const TrajectoryMetricsOptions& options, double max_map_distance_m) {
  const auto sorted = [](std::vector<StampedPose2d> t) {
    std::sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
    return t;
  };
  const std::vector<StampedPose2d> ref = sorted(reference), map_ref = sorted(map_reference);
  // The map's trajectory at its own estimate stamps: (truth, estimate) pairs.
  std::vector<std::pair<Rigid2d, Rigid2d>> map_pairs;
  for (const auto& e : map_estimate) {
    if (const auto t = InterpolatePose(map_ref, e.stamp_ns, options.max_association_gap_s)) map_pairs.emplace_back(*t, e.T_world_vehicle);
  }
  MapRelativeError out;
  double sum_sq = 0.0;
  for (const auto& e : estimate) {
    const auto truth = InterpolatePose(ref, e.stamp_ns, options.max_association_gap_s);
    if (!truth) continue;
    const std::pair<Rigid2d, Rigid2d>* nearest = nullptr;
    double best_m = max_map_distance_m;
    for (const auto& pair : map_pairs) {
      const double d = (pair.first.translation() - truth->translation()).norm();
      if (d <= best_m) {
        best_m = d;
        nearest = &pair;
      }
    }
    if (nearest == nullptr) continue;
    const Rigid2d expected = nearest->second * nearest->first.inverse() * *truth;
    sum_sq += (expected.translation() - e.T_world_vehicle.translation()).squaredNorm();
    ++out.compared_poses;
  }
  if (out.compared_poses < 2) {
    return InvalidArgument("only " + std::to_string(out.compared_poses) + " estimated poses pass within " +
                           std::to_string(max_map_distance_m) + " m of the map's trajectory: nothing to compare");
  }
  out.rmse_m = std::sqrt(sum_sq / static_cast<double>(out.compared_poses));
  return out;
}

Rigid2d AlignSe2(const std::vector<Eigen::Vector2d>& ref, const std::vector<Eigen::Vector2d>& est) {
  return FitRigid2d(est, ref);
}

StatusOr<TrajectoryMetrics> EvaluateTrajectory(const std::vector<StampedPose2d>& reference,
                                               const std::vector<StampedPose2d>& estimate,
                                               const TrajectoryMetricsOptions& options) {
  std::vector<StampedPose2d> ref_sorted = reference;
  std::sort(ref_sorted.begin(), ref_sorted.end(), [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
  std::vector<Rigid2d> ref_at, est_at;
  std::vector<int64_t> stamps;
  for (const auto& e : estimate) {
    if (const auto r = InterpolatePose(ref_sorted, e.stamp_ns, options.max_association_gap_s)) {
      ref_at.push_back(*r);
      est_at.push_back(e.T_world_vehicle);
      stamps.push_back(e.stamp_ns);
    }
  }
  if (ref_at.size() < 2) {
    return InvalidArgument("only " + std::to_string(ref_at.size()) +
                           " estimated poses fall within the reference's time span: nothing to compare");
  }
  TrajectoryMetrics m;
  m.matched_poses = ref_at.size();
  std::vector<Eigen::Vector2d> rp, ep;
  for (std::size_t i = 0; i < ref_at.size(); ++i) {
    rp.push_back(ref_at[i].translation());
    ep.push_back(est_at[i].translation());
  }
  m.T_reference_estimate = AlignSe2(rp, ep);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < rp.size(); ++i) {
    const double e = (rp[i] - m.T_reference_estimate * ep[i]).norm();
    sum_sq += e * e;
    m.ate_max_m = std::max(m.ate_max_m, e);
  }
  m.ate_rmse_m = std::sqrt(sum_sq / static_cast<double>(rp.size()));
  double world_sum_sq = 0.0;
  for (std::size_t i = 0; i < rp.size(); ++i) world_sum_sq += (rp[i] - ep[i]).squaredNorm();
  m.world_rmse_m = std::sqrt(world_sum_sq / static_cast<double>(rp.size()));

  // RPE over pairs delta_s apart (TUM): for each i, the first j with stamp >= stamp_i + delta.
  const int64_t delta_ns = SecondsToNanos(options.rpe_delta_s);
  double sum_t = 0.0, sum_r = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < stamps.size() && stamps[j] < stamps[i] + delta_ns) ++j;
    if (j >= stamps.size()) break;
    const Rigid2d err = RelativeError(ref_at[i], ref_at[j], est_at[i], est_at[j]);
    sum_t += err.translation().squaredNorm();
    sum_r += err.yaw_rad() * err.yaw_rad();
    ++m.rpe_pairs;
  }
  if (m.rpe_pairs > 0) {
    m.rpe_trans_m = std::sqrt(sum_t / static_cast<double>(m.rpe_pairs));
    m.rpe_rot_deg = RadToDeg(std::sqrt(sum_r / static_cast<double>(m.rpe_pairs)));
  }

  // Drift over path segments (KITTI): distance along the reference from each start pose.
  std::vector<double> dist(ref_at.size(), 0.0);
  for (std::size_t i = 1; i < ref_at.size(); ++i) {
    dist[i] = dist[i - 1] + (ref_at[i].translation() - ref_at[i - 1].translation()).norm();
  }
  m.reference_length_m = dist.back();
  const SegmentErrors single = SegmentErrorsOver(ref_at, est_at, dist, options.segment_m);
  m.drift_segments = single.segments;
  const double sum_drift = single.sum_translation_ratio, sum_rot = single.sum_rotation_rad_per_m;
  SegmentErrors all;
  for (const double length_m : options.segment_lengths_m) {
    const SegmentErrors e = SegmentErrorsOver(ref_at, est_at, dist, length_m);
    if (e.segments == 0) continue;
    all.segments += e.segments;
    all.sum_translation_ratio += e.sum_translation_ratio;
    all.sum_rotation_rad_per_m += e.sum_rotation_rad_per_m;
    m.segment_drift_lengths_m.push_back(length_m);
  }
  if (all.segments > 0) {
    m.segment_drift_segments = all.segments;
    m.segment_drift_pct = 100.0 * all.sum_translation_ratio / static_cast<double>(all.segments);
    m.segment_drift_rot_deg_per_100m = RadToDeg(all.sum_rotation_rad_per_m / static_cast<double>(all.segments)) * 100.0;
  }
  if (m.drift_segments > 0) {
    m.drift_pct = 100.0 * sum_drift / static_cast<double>(m.drift_segments);
    m.drift_rot_deg_per_100m = RadToDeg(sum_rot / static_cast<double>(m.drift_segments)) * 100.0;
  } else {
    char note[160];
    std::snprintf(note, sizeof(note), "the drive (%.1f m along the reference) is shorter than one %g m segment",
                  m.reference_length_m, options.segment_m);
    m.drift_note = note;
  }
  return m;
}

}  // namespace fleetslam
