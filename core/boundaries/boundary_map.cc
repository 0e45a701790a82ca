#include "core/boundaries/boundary_map.h"

#include <cmath>

#include "core/common/math.h"
#include "core/common/option_checks.h"

namespace fleetslam {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Unit direction of a line at vertex i (from its neighbours).
Eigen::Vector2d DirectionAt(const std::vector<Eigen::Vector2d>& pts, std::size_t i) {
  if (pts.size() < 2) return Eigen::Vector2d::Zero();
  const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, pts.size() - 1);
  const Eigen::Vector2d d = pts[b] - pts[a];
  return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d::Zero();
}

// |cos| of the angle between two unit directions, 1 for an undefined one.
double Agreement(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  if (a.isZero() || b.isZero()) return 1.0;
  return std::abs(a.dot(b));
}

void Blend(Eigen::Vector2d* v, double* w, const Eigen::Vector2d& p, double wp) {
  *v = (*w * *v + wp * p) / (*w + wp);
  *w += wp;
}

}  // namespace

// Directions agree within fuse_angle_rad either way along a line (Agreement is |cos|): at most pi/2.
bool BoundaryMapOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("fuse_radius_m", fuse_radius_m)
      .InClosed("fuse_angle_rad", fuse_angle_rad, 0.0, 0.5 * kPi)
      .Positive("vertex_spacing_m", vertex_spacing_m)
      .NonNegative("max_gap_m", max_gap_m)
      .InClosed("min_confidence", min_confidence, 0.0, 1.0)
      .ok();
}

void BoundaryMap::Add(const std::string& vehicle_id, const BoundaryFrameResult& frame) {
  const Eigen::Vector2d vehicle = frame.T_world_vehicle.translation();
  for (const auto& b : frame.boundaries) {
    if (!b.measured || b.mass.boundary < options_.min_confidence || b.points_world.size() < 2) continue;
    std::size_t near = 0;
    for (std::size_t i = 1; i < b.points_world.size(); ++i) {
      if ((b.points_world[i] - vehicle).squaredNorm() < (b.points_world[near] - vehicle).squaredNorm()) near = i;
    }
    AddPoint(vehicle_id, b.points_world[near], DirectionAt(b.points_world, near), b.mass.boundary, b.mass);
  }
}

void BoundaryMap::AddPoint(const std::string& vehicle_id, const Eigen::Vector2d& p, const Eigen::Vector2d& dir,
                           double weight, const BoundaryMass& mass) {
  const double min_cos = std::cos(options_.fuse_angle_rad);
  const auto touch = [&](FusedBoundary& l) {
    l.mass = mass;
    l.vehicles.insert(vehicle_id);
  };
  // 1. Extending a line beyond one of its ends.
  for (auto& l : lines_) {
    for (int end = 0; end < 2; ++end) {
      const std::size_t i = end == 0 ? 0 : l.points_world.size() - 1;
      Eigen::Vector2d out = DirectionAt(l.points_world, i);
      if (out.isZero()) out = dir;
      if (end == 0) out = -out;
      const Eigen::Vector2d rel = p - l.points_world[i];
      const double along = rel.dot(out), across = std::abs(Cross(out, rel));
      if (along <= 0.0 || along > options_.max_gap_m || across > options_.fuse_radius_m || Agreement(out, dir) < min_cos) continue;
      if (along < options_.vertex_spacing_m && l.points_world.size() > 1) {
        Blend(&l.points_world[i], &l.weight[i], p, weight);
        ++l.observations[i];
      } else if (end == 0) {
        l.points_world.insert(l.points_world.begin(), p);
        l.weight.insert(l.weight.begin(), weight);
        l.observations.insert(l.observations.begin(), 1);
      } else {
        l.points_world.push_back(p);
        l.weight.push_back(weight);
        l.observations.push_back(1);
      }
      touch(l);
      return;
    }
  }
  // 2. Alongside a vertex of a line already mapped.
  FusedBoundary* best = nullptr;
  std::size_t best_i = 0;
  double best_d = options_.fuse_radius_m;
  for (auto& l : lines_) {
    for (std::size_t i = 0; i < l.points_world.size(); ++i) {
      const double d = (l.points_world[i] - p).norm();
      if (d <= best_d && Agreement(DirectionAt(l.points_world, i), dir) >= min_cos) {
        best = &l;
        best_i = i;
        best_d = d;
      }
    }
  }
  if (best) {
    Blend(&best->points_world[best_i], &best->weight[best_i], p, weight);
    ++best->observations[best_i];
    touch(*best);
    return;
  }
  // 3. A new line.
  FusedBoundary l;
  l.id = next_id_++;
  l.points_world = {p};
  l.weight = {weight};
  l.observations = {1};
  touch(l);
  lines_.push_back(std::move(l));
}

std::vector<FusedBoundary> BoundaryMap::Query(const std::optional<WorldRegion>& region) const {
  std::vector<FusedBoundary> out;
  for (const auto& l : lines_) {
    if (l.points_world.size() < 2) continue;
    bool inside = !region;
    for (const auto& p : l.points_world) {
      if (inside) break;
      inside = p.x() >= region->min_x_m && p.x() <= region->max_x_m && p.y() >= region->min_y_m && p.y() <= region->max_y_m;
    }
    if (inside) out.push_back(l);
  }
  return out;
}

}  // namespace fleetslam
