#include "core/optimization/trajectory_error.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

std::map<PoseGraphNodeId, Rigid2d> Path() {
  std::map<PoseGraphNodeId, Rigid2d> path;
  for (int k = 0; k < 20; ++k) path[k] = Rigid2d({0.5 * k, 0.1 * k * k}, 0.05 * k);
  return path;
}

TEST(TrajectoryErrorTest, RigidlyMovedCopyHasZeroError) {
  const auto reference = Path();
  std::map<PoseGraphNodeId, Rigid2d> estimate;
  const Rigid2d offset({3.0, -7.0}, 1.2);
  for (const auto& [id, T] : reference) estimate[id] = offset * T;
  const StatusOr<AbsoluteTrajectoryError> ate = ComputeAte(estimate, reference);
  ASSERT_TRUE(ate.ok());
  EXPECT_EQ(ate->matched_poses, 20u);
  EXPECT_NEAR(ate->rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(ate->rotation_rmse_rad, 0.0, 1e-9);
}

TEST(TrajectoryErrorTest, AlternatingOffsetIsMeasured) {
  const auto reference = Path();
  std::map<PoseGraphNodeId, Rigid2d> estimate;
  // +-0.1 m perpendicular to nothing in particular: alternating sign, so alignment cannot remove it.
  for (const auto& [id, T] : reference) {
    estimate[id] = Rigid2d(T.translation() + Eigen::Vector2d(0.0, id % 2 == 0 ? 0.1 : -0.1), T.yaw_rad());
  }
  const StatusOr<AbsoluteTrajectoryError> ate = ComputeAte(estimate, reference);
  ASSERT_TRUE(ate.ok());
  EXPECT_NEAR(ate->rmse_m, 0.1, 0.01);
}

TEST(TrajectoryErrorTest, Works3dAndNeedsThreeCommonPoses) {
  std::map<PoseGraphNodeId, Pose3d> a, b;
  for (int k = 0; k < 5; ++k) {
    a[k] = Pose3d{{1.0 * k, 0.5 * k * k, 0.1 * k}, Eigen::Quaterniond::Identity()};
    b[k + 3] = a[k];
  }
  EXPECT_EQ(ComputeAte(a, b).status().code(), StatusCode::kFailedPrecondition);  // ids 3, 4 only
  const Pose3d offset{{1.0, 2.0, 3.0}, Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()))};
  std::map<PoseGraphNodeId, Pose3d> moved;
  for (const auto& [id, T] : a) moved[id] = offset * T;
  EXPECT_NEAR(ComputeAte(moved, a).value().rmse_m, 0.0, 1e-9);
}

}  // namespace
}  // namespace fleetslam
