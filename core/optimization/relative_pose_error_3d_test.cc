#include "core/optimization/relative_pose_error_3d.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "core/optimization/information_matrix.h"
#include "core/optimization/numeric_jacobian_test_util.h"

namespace fleetslam {
namespace {

Eigen::Quaterniond RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

Eigen::Matrix<double, 6, 6> TestInformation() {
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();
  information.diagonal() << 10.0, 10.0, 10.0, 400.0, 400.0, 100.0;
  information(3, 5) = information(5, 3) = 2.0;  // like sphere2500.g2o
  return information;
}

std::vector<double> Coefficients(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }
std::vector<double> Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

TEST(RelativePoseError3dTest, ZeroAtConsistentPosesAndForEitherQuaternionSign) {
  std::mt19937 rng(3);
  const Pose3d T_w_i{{1.0, 2.0, 3.0}, RandomRotation(rng)};
  const Pose3d T_i_j{{0.5, -0.2, 0.1}, RandomRotation(rng)};
  const Pose3d T_w_j = T_w_i * T_i_j;
  const RelativePoseError3d error(T_i_j, SqrtInformation<6>(TestInformation()));
  Eigen::Matrix<double, 6, 1> r;
  const Eigen::Quaterniond q_j_flipped(-T_w_j.rotation.w(), -T_w_j.rotation.x(), -T_w_j.rotation.y(),
                                       -T_w_j.rotation.z());
  for (const Eigen::Quaterniond& q_j : {T_w_j.rotation, q_j_flipped}) {
    error(T_w_i.translation_m.data(), T_w_i.rotation.coeffs().data(), T_w_j.translation_m.data(), q_j.coeffs().data(),
          r.data());
    EXPECT_LT(r.norm(), 1e-9);
  }
}

TEST(RelativePoseError3dTest, RotationErrorIsTheQuaternionVectorPart) {
  const Pose3d identity;
  const double angle = 0.2;
  const Pose3d T_w_j{{0.0, 0.0, 0.0}, Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()))};
  Eigen::Matrix<double, 6, 1> e;
  RelativePoseError3d(identity, Eigen::Matrix<double, 6, 6>::Identity())(
      identity.translation_m.data(), identity.rotation.coeffs().data(), T_w_j.translation_m.data(),
      T_w_j.rotation.coeffs().data(), e.data());
  EXPECT_NEAR(e[5], std::sin(angle / 2), 1e-12);  // g2o's convention: half the angle, not the angle
  EXPECT_NEAR(e.head<5>().norm(), 0.0, 1e-12);
}

TEST(RelativePoseError3dTest, AutoDiffJacobianMatchesCentralDifferences) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose3d T_i_j{{u(rng), u(rng), u(rng)}, RandomRotation(rng)};
    std::unique_ptr<ceres::CostFunction> cost(
        RelativePoseError3d::Create(T_i_j, SqrtInformation<6>(TestInformation())));
    const Pose3d T_w_i{{u(rng), u(rng), u(rng)}, RandomRotation(rng)};
    // Node j near the measurement (w of the error quaternion far from 0, where the sign flip sits).
    const Eigen::Quaterniond noise(Eigen::AngleAxisd(0.2, Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
    const Pose3d T_w_j = T_w_i * T_i_j * Pose3d{{0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)}, noise};
    EXPECT_LT(testing::MaxJacobianError(*cost, {Vector(T_w_i.translation_m), Coefficients(T_w_i.rotation),
                                                Vector(T_w_j.translation_m), Coefficients(T_w_j.rotation)}),
              1e-6)
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace fleetslam
