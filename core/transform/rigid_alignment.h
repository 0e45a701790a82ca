// The least-squares rigid alignment of two point sets: (R, t) minimising sum_k w_k ||R src_k + t - dst_k||^2
// (Umeyama, PAMI 1991, eqs. 38-41 with scale c = 1, weighted). One implementation for every user: trajectory
// error (after alignment), pose-graph benchmarks, and the GNSS placement of a vehicle's odometry frame.
// Written out rather than Eigen::umeyama, which trips a false GCC 12 -Wstringop-overread in Release and has
// no weights.
#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>
#include <vector>

#include "core/transform/rigid2.h"

namespace fleetslam {

template <int D>
struct RigidAlignment {
  Eigen::Matrix<double, D, D> R = Eigen::Matrix<double, D, D>::Identity();
  Eigen::Matrix<double, D, 1> t = Eigen::Matrix<double, D, 1>::Zero();
};

// Columns are points; `weights` (one per column, > 0) may be empty for equal weights. Needs at least one
// point; with fewer than D non-collinear points the rotation is not unique (any minimiser is returned).
template <int D>
RigidAlignment<D> AlignRigid(const Eigen::Matrix<double, D, Eigen::Dynamic>& src,
                             const Eigen::Matrix<double, D, Eigen::Dynamic>& dst,
                             const std::vector<double>& weights = {}) {
  const Eigen::Index n = src.cols();
  Eigen::VectorXd w = Eigen::VectorXd::Ones(n);
  if (!weights.empty()) w = Eigen::Map<const Eigen::VectorXd>(weights.data(), n);
  const double w_sum = w.sum();
  const Eigen::Matrix<double, D, 1> mu_src = src * w / w_sum;
  const Eigen::Matrix<double, D, 1> mu_dst = dst * w / w_sum;
  const Eigen::Matrix<double, D, D> sigma =
      (dst.colwise() - mu_dst) * w.asDiagonal() * (src.colwise() - mu_src).transpose();  // eq. 38 (times sum w)
  const Eigen::JacobiSVD<Eigen::Matrix<double, D, D>> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix<double, D, 1> s = Eigen::Matrix<double, D, 1>::Ones();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) s[D - 1] = -1.0;  // eq. 39
  RigidAlignment<D> a;
  a.R = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();  // eq. 40
  a.t = mu_dst - a.R * mu_src;                                       // eq. 41
  return a;
}

// The planar case as a Rigid2d: T with T * from_k ~ to_k. Sizes must match (and `weights`, if given).
Rigid2d FitRigid2d(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                   const std::vector<double>& weights = {});

}  // namespace fleetslam
