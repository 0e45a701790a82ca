#include "tools/sim/path.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/common/math.h"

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
  pieces_.push_back({End(), length_m_, length_m, 0.0});
  length_m_ += length_m;
  return *this;
}

Path& Path::Arc(double radius_m, double angle_rad) {
  const double k = (angle_rad >= 0 ? 1.0 : -1.0) / radius_m;
  const double length = radius_m * std::abs(angle_rad);
  pieces_.push_back({End(), length_m_, length, k});
  length_m_ += length;
  return *this;
}

Path& Path::SetOpen(bool open) {
  open_ = open;
  return *this;
}

PathPoint Path::At(double s_m) const {
  if (pieces_.empty()) return {start_, 0.0};
  double s = s_m;
  if (open_) {
    s = std::clamp(s, 0.0, length_m_);
  } else {
    s = std::fmod(s, length_m_);
    if (s < 0) s += length_m_;
  }
  // The last piece starting at or before s.
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s, [](double v, const Piece& p) { return v < p.start_s_m; });
  const Piece& p = it == pieces_.begin() ? pieces_.front() : *std::prev(it);
  const double along = std::clamp(s - p.start_s_m, 0.0, p.length_m);
  return {Advance(p.start, along, p.curvature_1pm), p.curvature_1pm};
}

Path Path::Offset(double left_m) const {
  Path out(start_ * Rigid2d({0.0, left_m}, 0.0));
  out.open_ = open_;
  for (const Piece& p : pieces_) {
    if (std::abs(p.curvature_1pm) < 1e-12) {
      out.Straight(p.length_m);
      continue;
    }
    const double radius = 1.0 / std::abs(p.curvature_1pm);
    const double angle = p.curvature_1pm * p.length_m;
    const double new_radius = p.curvature_1pm > 0 ? radius - left_m : radius + left_m;
    assert(new_radius > 0.0 && "Path::Offset: the offset is larger than an arc's radius");
    out.Arc(new_radius, angle);
  }
  return out;
}

Path Path::Reversed() const {
  Path out(End() * Rigid2d({0.0, 0.0}, kPi));
  out.open_ = open_;
  for (auto it = pieces_.rbegin(); it != pieces_.rend(); ++it) {
    if (std::abs(it->curvature_1pm) < 1e-12) {
      out.Straight(it->length_m);
    } else {
      // Driven backwards, a left turn is a right turn of the same radius.
      out.Arc(1.0 / std::abs(it->curvature_1pm), -it->curvature_1pm * it->length_m);
    }
  }
  return out;
}

}  // namespace fleetslam::sim
