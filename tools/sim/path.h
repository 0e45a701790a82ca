// A drive path made of straight lines, circular arcs and clothoids (curvature linear in arc length),
// parametrised by arc length. Closed paths (the default: loops driven round and round) wrap around; open
// paths (a road from A to B) stop at their ends.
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
  // A clothoid: curvature from `from_1pm` to `to_1pm`, linear in arc length.
  Path& Clothoid(double length_m, double from_1pm, double to_1pm);
  // At() clamps to [0, length] instead of wrapping round.
  Path& SetOpen(bool open = true);

  // The same path with a clothoid transition centred on every curvature step, so the driven curvature (and
  // yaw rate and lateral acceleration) is continuous. A step of Δκ gets the length |Δκ| v³ / j that keeps
  // the lateral jerk v³ dκ/ds at the design speed v within `max_lateral_jerk_mps3`, capped at 90 % of the
  // shorter neighbouring piece. Total turn is kept; the straights on either side of each bend are moved
  // along their own lines (the classic spiral-arc-spiral shift), so outside the bends the geometry is
  // unchanged and closed paths still close. Only for paths of straights and arcs, before any Offset().
  Path WithTransitions(double design_speed_mps, double max_lateral_jerk_mps3 = 1.5) const;

  double length_m() const { return length_m_; }
  bool open() const { return open_; }
  const Rigid2d& start() const { return start_; }
  Rigid2d End() const;
  // Pose at arc length `s_m`: wrapping around for closed paths, clamped to the ends for open ones.
  PathPoint At(double s_m) const;

  // The parallel path `left_m` to the left (negative: to the right), e.g. a lane from a road centreline.
  // Exact for every piece: arcs keep their angle (left arcs shrink and right arcs grow by `left_m`), clothoids
  // become their exact parallel curves. Arc length changes; curves must keep a positive radius.
  Path Offset(double left_m) const;
  // The same curve driven the other way (end to start), e.g. the opposite carriageway.
  Path Reversed() const;

 private:
  // A piece runs `offset_m` to the left of a base curve of curvature k0 + (k1 - k0) u / base_length (u the
  // base arc length). Its own arc length is s(u) = u - offset (k0 u + (k1 - k0) u² / (2 base_length)).
  struct Piece {
    Rigid2d base_start;
    double start_s_m = 0.0;
    double length_m = 0.0;
    double base_length_m = 0.0;
    double k0_1pm = 0.0, k1_1pm = 0.0;
    double offset_m = 0.0;
    std::vector<Rigid2d> nodes;  // clothoids: base poses every base_length / (nodes.size() - 1)
  };
  static Piece MakePiece(const Rigid2d& base_start, double base_length_m, double k0_1pm, double k1_1pm,
                         double offset_m);
  static Rigid2d BasePose(const Piece& p, double u_m);
  static PathPoint PieceAt(const Piece& p, double along_m);
  void Append(Piece p);

  Rigid2d start_;
  std::vector<Piece> pieces_;
  double length_m_ = 0.0;
  bool open_ = false;
};

}  // namespace fleetslam::sim
