#include "core/mapping/ray_insertion.h"

#include <algorithm>
#include <cmath>

namespace fleetslam {
namespace {

void Extend(const CellIndex& c, std::optional<CellBounds>* b) {
  if (!*b) {
    *b = CellBounds{c, c};
    return;
  }
  (*b)->min = {std::min((*b)->min.x, c.x), std::min((*b)->min.y, c.y)};
  (*b)->max = {std::max((*b)->max.x, c.x), std::max((*b)->max.y, c.y)};
}

}  // namespace

std::optional<CellBounds> InsertRays(const std::vector<Ray>& rays, const RayInsertionOptions& options,
                                     ProbabilityGrid* grid) {
  std::optional<CellBounds> touched;
  const float free_log_odds = ProbabilityToLogOdds(options.p_free);
  const double res = grid->resolution_m();
  for (const Ray& ray : rays) {
    const Eigen::Vector2d delta = ray.hit_world_m - ray.origin_world_m;
    const double range_m = delta.norm();
    if (!(range_m > 1e-6)) continue;
    const Eigen::Vector2d dir = delta / range_m;
    const double sigma = std::max(ray.range_sigma_m, options.min_range_sigma_m);
    const double start_m = std::max(0.0, range_m - options.max_free_ray_m);
    const double end_m = range_m + 2.0 * sigma;
    // Walk the ray in half-cell steps and update each distinct cell once, with the model value at the
    // distance of the first sample that entered it.
    CellIndex last{INT64_MIN, INT64_MIN};
    const double step = 0.5 * res;
    for (double r = start_m; r <= end_m; r += step) {
      const CellIndex cell = grid->CellOf(ray.origin_world_m + r * dir);
      if (cell == last) continue;
      last = cell;
      const double d = r - range_m;
      float update;
      if (d < -2.0 * sigma) {
        update = free_log_odds;
      } else {
        const double p = 0.5 + (options.p_hit - 0.5) * std::exp(-d * d / (2.0 * sigma * sigma));
        update = ProbabilityToLogOdds(p);
      }
      grid->AddLogOdds(cell, update);
      Extend(cell, &touched);
    }
  }
  return touched;
}

}  // namespace fleetslam
