// A closed drive path made of straight lines and circular arcs, parametrised by arc length.
#pragma once

#include <vector>

#include "core/transform/rigid2.h"

namespace fleetslam::sim {

struct PathPoint {
  Rigid2d T_world_vehicle;
  double curvature_1pm = 0.0;  // 1 / turn radius, positive to the left
};

class Path {
 public:
  explicit Path(const Rigid2d& start) : start_(start) {}
  Path& Straight(double length_m);
  Path& Arc(double radius_m, double angle_rad);  // positive angle turns left

  double length_m() const { return length_m_; }
  // Pose at arc length `s_m`, wrapping around for closed paths.
  PathPoint At(double s_m) const;

 private:
  struct Piece {
    Rigid2d start;
    double length_m;
    double curvature_1pm;
  };
  Rigid2d End() const;

  Rigid2d start_;
  std::vector<Piece> pieces_;
  double length_m_ = 0.0;
};

}  // namespace fleetslam::sim
