// Information matrices of measurements and their square roots, as the factors use them.
//
// A factor whitens its error e with the upper-triangular square root S of the information Omega:
// r = S e with S^T S = Omega, so that ||r||^2 = e^T Omega e (the Mahalanobis distance; Triggs et al.,
// "Bundle adjustment - a modern synthesis", 2000, sec. 3). S = L^T of the Cholesky factor Omega = L L^T.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <string>

#include "core/common/status.h"

namespace fleetslam {

// OK if `information` is finite, symmetric (to 1e-9 relative) and positive definite; otherwise
// INVALID_ARGUMENT naming `what`.
template <int N>
Status ValidateInformation(const Eigen::Matrix<double, N, N>& information, const std::string& what) {
  if (!information.allFinite()) return InvalidArgument(what + ": information matrix has a non-finite entry");
  const double scale = information.cwiseAbs().maxCoeff();
  if ((information - information.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    return InvalidArgument(what + ": information matrix is not symmetric");
  }
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(information);
  if (llt.info() != Eigen::Success || !(llt.matrixL().toDenseMatrix().diagonal().array() > 0.0).all()) {
    return InvalidArgument(what + ": information matrix is not positive definite");
  }
  return Status::Ok();
}

// The upper-triangular S with S^T S = information. Call only on a validated matrix.
template <int N>
Eigen::Matrix<double, N, N> SqrtInformation(const Eigen::Matrix<double, N, N>& information) {
  const Eigen::Matrix<double, N, N> symmetric = 0.5 * (information + information.transpose());
  return Eigen::LLT<Eigen::Matrix<double, N, N>>(symmetric).matrixU();
}

// The information of a measurement given its covariance (e.g. the EKF's relative-motion covariance).
template <int N>
StatusOr<Eigen::Matrix<double, N, N>> InformationFromCovariance(const Eigen::Matrix<double, N, N>& covariance,
                                                                const std::string& what) {
  FLEETSLAM_RETURN_IF_ERROR(ValidateInformation<N>(covariance, what + " (covariance)"));
  const Eigen::Matrix<double, N, N> information = covariance.inverse();
  return Eigen::Matrix<double, N, N>(0.5 * (information + information.transpose()));
}

}  // namespace fleetslam
