#include "core/transform/rigid_alignment.h"

#include <cmath>

namespace fleetslam {

Rigid2d FitRigid2d(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                   const std::vector<double>& weights) {
  const Eigen::Index n = static_cast<Eigen::Index>(from.size());
  Eigen::Matrix<double, 2, Eigen::Dynamic> src(2, n), dst(2, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    src.col(k) = from[static_cast<std::size_t>(k)];
    dst.col(k) = to[static_cast<std::size_t>(k)];
  }
  const RigidAlignment<2> a = AlignRigid<2>(src, dst, weights);
  return Rigid2d(a.t, std::atan2(a.R(1, 0), a.R(0, 0)));
}

}  // namespace fleetslam
