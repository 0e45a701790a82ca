#include "tools/sim/route.h"

#include <cassert>
#include <cmath>

#include "core/common/math.h"

namespace fleetslam::sim {

RouteBuilder& RouteBuilder::Corner(const Eigen::Vector2d& at_m, double radius_m) {
  nodes_.push_back({at_m, false, radius_m, 0.0});
  return *this;
}

RouteBuilder& RouteBuilder::Roundabout(const Eigen::Vector2d& center_m, double ring_radius_m, double entry_radius_m) {
  nodes_.push_back({center_m, true, ring_radius_m, entry_radius_m});
  return *this;
}

Path RouteBuilder::Finish(const Eigen::Vector2d& end_m) const {
  std::vector<Eigen::Vector2d> points{start_m_};
  for (const Node& n : nodes_) points.push_back(n.at_m);
  points.push_back(end_m);
  Path p = Build(points, false);
  p.SetOpen();
  return p;
}

Path RouteBuilder::Close() const {
  std::vector<Eigen::Vector2d> points{start_m_};
  for (const Node& n : nodes_) points.push_back(n.at_m);
  points.push_back(start_m_);
  return Build(points, true);
}

Path RouteBuilder::Build(const std::vector<Eigen::Vector2d>& points, bool closed) const {
  const std::size_t legs = points.size() - 1;
  std::vector<double> heading(legs), length(legs);
  for (std::size_t i = 0; i < legs; ++i) {
    const Eigen::Vector2d d = points[i + 1] - points[i];
    heading[i] = std::atan2(d.y(), d.x());
    length[i] = d.norm();
  }
  if (closed) assert(std::abs(NormalizeAngle(heading.back() - heading.front())) < 1e-6 && "the start must be mid-leg");
  // How far before / after each node its curve starts / ends (the tangent length), and the curve itself.
  struct Turn {
    double tangent_m = 0.0;
    double delta_rad = 0.0;
  };
  std::vector<Turn> turns(nodes_.size());
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const Node& n = nodes_[k];
    turns[k].delta_rad = NormalizeAngle(heading[k + 1] - heading[k]);
    if (n.roundabout) {
      // Entry circle (right turn, radius r) tangent to the ring (radius R) from outside: its centre is R + r
      // from the ring's, r to the right of the approach axis.
      turns[k].tangent_m = std::sqrt(n.radius_m * n.radius_m + 2.0 * n.radius_m * n.entry_radius_m);
    } else {
      turns[k].tangent_m = n.radius_m * std::tan(0.5 * std::abs(turns[k].delta_rad));
    }
  }
  Path path(Rigid2d(points[0], heading[0]));
  for (std::size_t i = 0; i < legs; ++i) {
    const double before = i > 0 ? turns[i - 1].tangent_m : 0.0;
    const double after = i < nodes_.size() ? turns[i].tangent_m : 0.0;
    const double straight = length[i] - before - after;
    assert(straight >= -1e-6 && "route legs too short for their corners");
    if (straight > 1e-9) path.Straight(straight);
    if (i >= nodes_.size()) continue;
    const Node& n = nodes_[i];
    const double delta = turns[i].delta_rad;
    if (!n.roundabout) {
      if (std::abs(delta) > 1e-9) path.Arc(n.radius_m, delta);
      continue;
    }
    const double phi = std::atan2(n.entry_radius_m, turns[i].tangent_m);
    const double alpha = 0.5 * kPi - phi;  // the entry (and exit) curve's turn to the right
    double ring = delta + 2.0 * alpha;      // counter-clockwise round the ring
    while (ring <= 1e-6) ring += 2.0 * kPi;
    path.Arc(n.entry_radius_m, -alpha).Arc(n.radius_m, ring).Arc(n.entry_radius_m, -alpha);
  }
  return path;
}

}  // namespace fleetslam::sim
