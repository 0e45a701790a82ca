// Rigid transforms in the plane (SE(2)).
//
// A Rigid2d named T_a_b maps points from frame b to frame a: p_a = T_a_b * p_b. Composition follows the
// names: T_a_c = T_a_b * T_b_c.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "core/common/math.h"

namespace fleetslam {

class Rigid2d {
 public:
  Rigid2d() = default;
  Rigid2d(const Eigen::Vector2d& translation_m, double yaw_rad)
      : translation_m_(translation_m), yaw_rad_(NormalizeAngle(yaw_rad)) {}
  static Rigid2d Identity() { return Rigid2d(); }

  const Eigen::Vector2d& translation() const { return translation_m_; }
  double x_m() const { return translation_m_.x(); }
  double y_m() const { return translation_m_.y(); }
  double yaw_rad() const { return yaw_rad_; }
  Eigen::Matrix2d rotation() const { return Eigen::Rotation2Dd(yaw_rad_).toRotationMatrix(); }

  Rigid2d inverse() const {
    const Eigen::Matrix2d r_inv = rotation().transpose();
    return Rigid2d(-(r_inv * translation_m_), -yaw_rad_);
  }

  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const { return rotation() * p + translation_m_; }
  Rigid2d operator*(const Rigid2d& rhs) const {
    return Rigid2d(rotation() * rhs.translation_m_ + translation_m_, yaw_rad_ + rhs.yaw_rad_);
  }

 private:
  Eigen::Vector2d translation_m_ = Eigen::Vector2d::Zero();
  double yaw_rad_ = 0.0;
};

// The planar part of a 3D pose: translation x, y and the rotation's yaw about +z.
inline Rigid2d ProjectToPlane(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d x_axis = T.rotation() * Eigen::Vector3d::UnitX();
  return Rigid2d(T.translation().head<2>(), std::atan2(x_axis.y(), x_axis.x()));
}

}  // namespace fleetslam
