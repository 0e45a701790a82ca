#include "core/optimization/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/transform/rigid_alignment.h"

namespace fleetslam {
namespace {

template <int D>
using Rotation = Eigen::Matrix<double, D, D>;

struct Sample2d {
  static constexpr int kDim = 2;
  static Eigen::Vector2d Position(const Rigid2d& T) { return T.translation(); }
  static Rotation<2> R(const Rigid2d& T) { return T.rotation(); }
};
struct Sample3d {
  static constexpr int kDim = 3;
  static Eigen::Vector3d Position(const Pose3d& T) { return T.translation_m; }
  static Rotation<3> R(const Pose3d& T) { return T.rotation.normalized().toRotationMatrix(); }
};

double RotationAngle(const Rotation<2>& R) { return std::abs(std::atan2(R(1, 0), R(0, 0))); }
double RotationAngle(const Rotation<3>& R) { return std::acos(std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0)); }

template <typename Traits, typename Pose>
StatusOr<AbsoluteTrajectoryError> Ate(const std::map<PoseGraphNodeId, Pose>& estimate,
                                      const std::map<PoseGraphNodeId, Pose>& reference) {
  constexpr int D = Traits::kDim;
  std::vector<std::pair<const Pose*, const Pose*>> pairs;
  for (const auto& [id, pose] : estimate) {
    const auto ref = reference.find(id);
    if (ref != reference.end()) pairs.emplace_back(&pose, &ref->second);
  }
  if (pairs.size() < 3) {
    return FailedPrecondition("ATE needs at least 3 poses common to estimate and reference, found " +
                              std::to_string(pairs.size()));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(pairs.size());
  Eigen::Matrix<double, D, Eigen::Dynamic> src(D, n), dst(D, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    src.col(k) = Traits::Position(*pairs[static_cast<std::size_t>(k)].first);
    dst.col(k) = Traits::Position(*pairs[static_cast<std::size_t>(k)].second);
  }
  const RigidAlignment<D> alignment = AlignRigid<D>(src, dst);
  const Rotation<D>& R_align = alignment.R;
  const Eigen::Matrix<double, D, 1>& t_align = alignment.t;
  AbsoluteTrajectoryError ate;
  ate.matched_poses = pairs.size();
  double sum_sq = 0.0, sum = 0.0, sum_sq_rot = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double d = (R_align * src.col(k) + t_align - dst.col(k)).norm();
    sum_sq += d * d;
    sum += d;
    ate.max_m = std::max(ate.max_m, d);
    const auto& [est, ref] = pairs[static_cast<std::size_t>(k)];
    const double angle = RotationAngle(Rotation<D>(Traits::R(*ref).transpose() * R_align * Traits::R(*est)));
    sum_sq_rot += angle * angle;
  }
  ate.rmse_m = std::sqrt(sum_sq / static_cast<double>(n));
  ate.mean_m = sum / static_cast<double>(n);
  ate.rotation_rmse_rad = std::sqrt(sum_sq_rot / static_cast<double>(n));
  return ate;
}

}  // namespace

StatusOr<AbsoluteTrajectoryError> ComputeAte(const std::map<PoseGraphNodeId, Rigid2d>& estimate,
                                             const std::map<PoseGraphNodeId, Rigid2d>& reference) {
  return Ate<Sample2d>(estimate, reference);
}

StatusOr<AbsoluteTrajectoryError> ComputeAte(const std::map<PoseGraphNodeId, Pose3d>& estimate,
                                             const std::map<PoseGraphNodeId, Pose3d>& reference) {
  return Ate<Sample3d>(estimate, reference);
}

}  // namespace fleetslam
