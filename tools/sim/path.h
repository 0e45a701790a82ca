// A drive path made of straight lines and circular arcs, parametrised by arc length. Closed paths (the
// default: loops driven round and round) wrap around; open paths (a road from A to B) stop at their ends.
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
  // At() clamps to [0, length] instead of wrapping round.
  Path& SetOpen(bool open = true);

  double length_m() const { return length_m_; }
  bool open() const { return open_; }
  const Rigid2d& start() const { return start_; }
  Rigid2d End() const;
  // Pose at arc length `s_m`: wrapping around for closed paths, clamped to the ends for open ones.
  PathPoint At(double s_m) const;

  // The parallel path `left_m` to the left (negative: to the right), e.g. a lane from a road centreline.
  // Arcs keep their angle; left arcs shrink and right arcs grow by `left_m`, so the result stays tangent-
  // continuous. Arc length changes; arcs must keep a positive radius.
  Path Offset(double left_m) const;
  // The same curve driven the other way (end to start), e.g. the opposite carriageway.
  Path Reversed() const;

 private:
  struct Piece {
    Rigid2d start;
    double start_s_m;
    double length_m;
    double curvature_1pm;
  };

  Rigid2d start_;
  std::vector<Piece> pieces_;
  double length_m_ = 0.0;
  bool open_ = false;
};

}  // namespace fleetslam::sim
