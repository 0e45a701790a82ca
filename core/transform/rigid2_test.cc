#include "core/transform/rigid2.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

TEST(Rigid2dTest, ComposeAndInverse) {
  const Rigid2d T_a_b({1.0, 2.0}, kPi / 2);
  const Rigid2d T_b_c({3.0, 0.0}, 0.25);
  const Rigid2d T_a_c = T_a_b * T_b_c;
  EXPECT_NEAR(T_a_c.x_m(), 1.0, 1e-12);
  EXPECT_NEAR(T_a_c.y_m(), 5.0, 1e-12);
  EXPECT_NEAR(T_a_c.yaw_rad(), kPi / 2 + 0.25, 1e-12);
  const Rigid2d identity = T_a_c * T_a_c.inverse();
  EXPECT_NEAR(identity.translation().norm(), 0.0, 1e-12);
  EXPECT_NEAR(identity.yaw_rad(), 0.0, 1e-12);
}

TEST(Rigid2dTest, TransformsPoints) {
  const Rigid2d T({1.0, 0.0}, kPi / 2);
  const Eigen::Vector2d p = T * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 1.0, 1e-12);
}

TEST(Rigid2dTest, YawIsNormalised) {
  EXPECT_NEAR(Rigid2d({0, 0}, 3 * kPi).yaw_rad(), -kPi, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-3 * kPi / 2), kPi / 2, 1e-12);
}

TEST(Rigid2dTest, ProjectsAYawedMountToThePlane) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(3.5, -0.8, 0.5));
  T.rotate(Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitZ()));
  const Rigid2d planar = ProjectToPlane(T);
  EXPECT_NEAR(planar.x_m(), 3.5, 1e-12);
  EXPECT_NEAR(planar.y_m(), -0.8, 1e-12);
  EXPECT_NEAR(planar.yaw_rad(), -0.7, 1e-12);
}

}  // namespace
}  // namespace fleetslam
