// Drive routes through a road network, from waypoints on the road centrelines: straight legs between them,
// a circular corner at each turn, and roundabouts driven counter-clockwise (right-hand traffic) with entry
// and exit curves tangent to the ring. A vehicle's lane is then route.Offset(-lane_offset).
#pragma once

#include <vector>

#include "tools/sim/path.h"

namespace fleetslam::sim {

class RouteBuilder {
 public:
  explicit RouteBuilder(const Eigen::Vector2d& start_m) : start_m_(start_m) {}
  // Turn at `at_m` onto the next leg with a corner of `radius_m` (on the centreline).
  RouteBuilder& Corner(const Eigen::Vector2d& at_m, double radius_m);
  // A roundabout centred at `center_m` whose approach legs point at its centre: entry curve of
  // `entry_radius_m`, round the ring at `ring_radius_m` (centreline), exit curve; where the next leg goes
  // decides how far round.
  RouteBuilder& Roundabout(const Eigen::Vector2d& center_m, double ring_radius_m, double entry_radius_m);

  // An open route ending at `end_m`.
  Path Finish(const Eigen::Vector2d& end_m) const;
  // A closed route: back to the start, which must lie on a straight leg (the last leg continues the first).
  Path Close() const;

 private:
  struct Node {
    Eigen::Vector2d at_m;
    bool roundabout = false;
    double radius_m = 0.0;        // corner radius, or ring radius
    double entry_radius_m = 0.0;  // roundabouts
  };
  Path Build(const std::vector<Eigen::Vector2d>& points, bool closed) const;

  Eigen::Vector2d start_m_;
  std::vector<Node> nodes_;
};

}  // namespace fleetslam::sim
