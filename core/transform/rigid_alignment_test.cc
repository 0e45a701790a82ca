#include "core/transform/rigid_alignment.h"

#include <gtest/gtest.h>

#include <random>

#include "core/common/math.h"

namespace fleetslam {
namespace {

TEST(RigidAlignmentTest, RecoversAPlanarTransformAndHonoursWeights) {
  const Rigid2d truth({12.0, -3.0}, 2.5);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  std::vector<Eigen::Vector2d> from, to;
  std::vector<double> weights;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector2d p(u(rng), u(rng));
    from.push_back(p);
    to.push_back(truth * p);
    weights.push_back(1.0);
  }
  const Rigid2d fit = FitRigid2d(from, to);
  EXPECT_NEAR((fit.translation() - truth.translation()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(NormalizeAngle(fit.yaw_rad() - truth.yaw_rad()), 0.0, 1e-12);
  // An outlier with (almost) no weight does not move the fit; with full weight it does.
  from.push_back({0.0, 0.0});
  to.push_back({500.0, 500.0});
  weights.push_back(1e-12);
  EXPECT_NEAR((FitRigid2d(from, to, weights).translation() - truth.translation()).norm(), 0.0, 1e-6);
  EXPECT_GT((FitRigid2d(from, to).translation() - truth.translation()).norm(), 1.0);
}

TEST(RigidAlignmentTest, ThreeDimensionalRotationHasNoReflection) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::Matrix<double, 3, Eigen::Dynamic> src(3, 4), dst(3, 4);
  src << 0, 1, 0, 0,  //
      0, 0, 1, 0,     //
      0, 0, 0, 1;
  for (int k = 0; k < 4; ++k) dst.col(k) = R * src.col(k) + Eigen::Vector3d(1, 2, 3);
  const RigidAlignment<3> a = AlignRigid<3>(src, dst);
  EXPECT_NEAR((a.R - R).norm(), 0.0, 1e-9);
  EXPECT_NEAR(a.R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((a.t - Eigen::Vector3d(1, 2, 3)).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace fleetslam
