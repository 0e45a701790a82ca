#include "tools/sim/path.h"

#include <cmath>

namespace fleetslam::sim {
namespace {

Rigid2d Advance(const Rigid2d& start, double s, double k) {
  const double th = start.yaw_rad();
  if (std::abs(k) < 1e-12) return Rigid2d(start.translation() + s * Eigen::Vector2d(std::cos(th), std::sin(th)), th);
  const double dth = k * s;
  const Eigen::Vector2d d((std::sin(th + dth) - std::sin(th)) / k, (std::cos(th) - std::cos(th + dth)) / k);
  return Rigid2d(start.translation() + d, th + dth);
}

}  // namespace

Rigid2d Path::End() const {
  if (pieces_.empty()) return start_;
  const Piece& p = pieces_.back();
  return Advance(p.start, p.length_m, p.curvature_1pm);
}

Path& Path::Straight(double length_m) {
  pieces_.push_back({End(), length_m, 0.0});
  length_m_ += length_m;
  return *this;
}

Path& Path::Arc(double radius_m, double angle_rad) {
  const double k = (angle_rad >= 0 ? 1.0 : -1.0) / radius_m;
  const double length = radius_m * std::abs(angle_rad);
  pieces_.push_back({End(), length, k});
  length_m_ += length;
  return *this;
}

PathPoint Path::At(double s_m) const {
  double s = std::fmod(s_m, length_m_);
  if (s < 0) s += length_m_;
  for (const Piece& p : pieces_) {
    if (s <= p.length_m) return {Advance(p.start, s, p.curvature_1pm), p.curvature_1pm};
    s -= p.length_m;
  }
  const Piece& last = pieces_.back();
  return {Advance(last.start, last.length_m, last.curvature_1pm), last.curvature_1pm};
}

}  // namespace fleetslam::sim
