#include "core/optimization/information_matrix.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fleetslam {
namespace {

TEST(InformationMatrixTest, SqrtInformationIsUpperTriangularSquareRoot) {
  Eigen::Matrix3d information;
  information << 115.2, -9.9, -7.1, -9.9, 347.4, 185.4, -7.1, 185.4, 224.6;
  ASSERT_TRUE(ValidateInformation<3>(information, "edge").ok());
  const Eigen::Matrix3d S = SqrtInformation<3>(information);
  EXPECT_NEAR((S.transpose() * S - information).norm(), 0.0, 1e-10);
  EXPECT_EQ(S(1, 0), 0.0);
  EXPECT_EQ(S(2, 0), 0.0);
  EXPECT_EQ(S(2, 1), 0.0);
}

TEST(InformationMatrixTest, RejectsBadMatrices) {
  Eigen::Matrix2d m;
  m << 1.0, 0.5, 0.4, 1.0;
  EXPECT_NE(ValidateInformation<2>(m, "gnss").message().find("not symmetric"), std::string::npos);
  m << 1.0, 2.0, 2.0, 1.0;
  EXPECT_NE(ValidateInformation<2>(m, "gnss").message().find("not positive definite"), std::string::npos);
  m << 1.0, 0.0, 0.0, NAN;
  const Status status = ValidateInformation<2>(m, "gnss fix 3");
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message().rfind("gnss fix 3", 0), 0u);
}

TEST(InformationMatrixTest, InformationFromCovarianceInverts) {
  Eigen::Matrix3d covariance = Eigen::Vector3d(0.01, 0.04, 0.0025).asDiagonal();  // EKF: 0.1 m, 0.2 m, 0.05 rad
  const StatusOr<Eigen::Matrix3d> information = InformationFromCovariance<3>(covariance, "odometry");
  ASSERT_TRUE(information.ok());
  EXPECT_NEAR((*information - Eigen::Vector3d(100.0, 25.0, 400.0).asDiagonal().toDenseMatrix()).norm(), 0.0, 1e-9);
  covariance(2, 2) = 0.0;
  EXPECT_FALSE(InformationFromCovariance<3>(covariance, "odometry").ok());
}

}  // namespace
}  // namespace fleetslam
