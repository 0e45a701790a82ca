#include "core/eval/fleet_merge_metrics.h"

#include <algorithm>
#include <cmath>

#include "core/common/math.h"
#include "core/eval/trajectory_metrics.h"
#include "core/transform/rigid_alignment.h"

namespace fleetslam {
namespace {

// Associated positions of one vehicle: the truth's and the estimate's.
struct Associated {
  std::vector<Eigen::Vector2d> reference, estimate;
};

Associated Associate(const FleetMergeVehicle& v, double max_gap_s) {
  std::vector<StampedPose2d> reference = v.reference;
  std::sort(reference.begin(), reference.end(), [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
  Associated out;
  for (const StampedPose2d& e : v.estimate) {
    if (const auto r = InterpolatePose(reference, e.stamp_ns, max_gap_s)) {
      out.reference.push_back(r->translation());
      out.estimate.push_back(e.T_world_vehicle.translation());
    }
  }
  return out;
}

double Rmse(const Rigid2d& T, const std::vector<Eigen::Vector2d>& reference,
            const std::vector<Eigen::Vector2d>& estimate) {
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i) sum_sq += (reference[i] - T * estimate[i]).squaredNorm();
  return std::sqrt(sum_sq / static_cast<double>(reference.size()));
}

bool KnownMerged(const std::optional<VehicleMergeState>& m) { return m && m->merged; }
bool KnownNotMerged(const std::optional<VehicleMergeState>& m) { return m && !m->merged; }

}  // namespace

StatusOr<FleetMergeMetrics> EvaluateFleetMerge(std::vector<FleetMergeVehicle> vehicles,
                                               const FleetMergeOptions& options) {
  if (vehicles.empty()) return InvalidArgument("no vehicle to score");
  std::sort(vehicles.begin(), vehicles.end(), [](const auto& a, const auto& b) { return a.vehicle_id < b.vehicle_id; });
  for (std::size_t i = 1; i < vehicles.size(); ++i) {
    if (vehicles[i].vehicle_id == vehicles[i - 1].vehicle_id) {
      return InvalidArgument("vehicle " + vehicles[i].vehicle_id + " is given twice");
    }
  }
  FleetMergeMetrics m;
  std::vector<Associated> associated;
  std::vector<Eigen::Vector2d> all_reference, all_estimate;
  m.all_merged = true;
  for (const FleetMergeVehicle& v : vehicles) {
    Associated a = Associate(v, options.max_association_gap_s);
    if (a.reference.size() < options.min_poses) {
      return InvalidArgument("vehicle " + v.vehicle_id + ": only " + std::to_string(a.reference.size()) + " of its " +
                             std::to_string(v.estimate.size()) +
                             " estimated poses fall within its truth's time span (" +
                             std::to_string(options.min_poses) + " needed)");
    }
    FleetMergeVehicleScore& s = m.vehicles.emplace_back();
    s.vehicle_id = v.vehicle_id;
    s.poses_used = a.reference.size();
    s.T_reference_estimate = FitRigid2d(a.estimate, a.reference);
    s.ate_rmse_m = Rmse(s.T_reference_estimate, a.reference, a.estimate);
    s.merge = v.merge;
    m.all_merged = m.all_merged && KnownMerged(v.merge);
    m.poses_used += s.poses_used;
    all_reference.insert(all_reference.end(), a.reference.begin(), a.reference.end());
    all_estimate.insert(all_estimate.end(), a.estimate.begin(), a.estimate.end());
    associated.push_back(std::move(a));
  }
  m.fleet_ate_rmse_m = Rmse(FitRigid2d(all_estimate, all_reference), all_reference, all_estimate);

  for (std::size_t i = 0; i < m.vehicles.size(); ++i) {
    for (std::size_t j = i + 1; j < m.vehicles.size(); ++j) {
      const FleetMergeVehicleScore &a = m.vehicles[i], &b = m.vehicles[j];
      FleetMergePairScore& p = m.pairs.emplace_back();
      p.vehicle_a = a.vehicle_id;
      p.vehicle_b = b.vehicle_id;
      const Rigid2d E = a.T_reference_estimate.inverse() * b.T_reference_estimate;
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (const Eigen::Vector2d& q : associated[i].estimate) c += q;
      for (const Eigen::Vector2d& q : associated[j].estimate) c += q;
      c /= static_cast<double>(associated[i].estimate.size() + associated[j].estimate.size());
      p.translation_error_m = (E * c - c).norm();
      p.orientation_error_deg = std::abs(E.yaw_rad()) * 180.0 / kPi;
      if (KnownMerged(a.merge) && KnownMerged(b.merge)) {
        p.merged = true;
        if (a.merge->merged_at_data_s && b.merge->merged_at_data_s) {
          const double ta = *a.merge->merged_at_data_s, tb = *b.merge->merged_at_data_s;
          p.merge_data_time_s = std::max(ta, tb);
          if (ta != tb) {
            p.merge_compute_ms = ta > tb ? a.merge->mean_attempt_ms : b.merge->mean_attempt_ms;
          } else if (a.merge->mean_attempt_ms && b.merge->mean_attempt_ms) {
            p.merge_compute_ms = std::max(*a.merge->mean_attempt_ms, *b.merge->mean_attempt_ms);
          } else {
            p.merge_compute_ms = a.merge->mean_attempt_ms ? a.merge->mean_attempt_ms : b.merge->mean_attempt_ms;
          }
        }
      } else if (KnownNotMerged(a.merge) || KnownNotMerged(b.merge)) {
        p.merged = false;
      }
    }
  }
  return m;
}

}  // namespace fleetslam
