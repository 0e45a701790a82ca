#include "core/mapping/ray_insertion.h"

#include <algorithm>
#include <cmath>

#include "core/common/option_checks.h"

namespace fleetslam {

// A hit more likely occupied than not, a pass more likely free: log-odds of opposite signs.
bool RayInsertionOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .InOpen("p_hit", p_hit, 0.5, 1.0)
      .InOpen("p_free", p_free, 0.0, 0.5)
      .NonNegative("min_range_sigma_m", min_range_sigma_m)
      .NonNegative("max_free_ray_m", max_free_ray_m)
      .InClosed("stop_free_at_probability", stop_free_at_probability, 0.0, 1.0)
      .ok();
}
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
  const auto cell_of = [grid](const Eigen::Vector2d& p) { return grid->CellOf(p); };
  for (const Ray& ray : rays) {
    TraceRay(
        ray, options, grid->resolution_m(), cell_of,
        [&](const CellIndex& cell, float update) {
          grid->AddLogOdds(cell, update);
          Extend(cell, &touched);
        },
        [grid](const CellIndex& cell) { return grid->LogOdds(cell).value_or(0.0f); });
  }
  return touched;
}

}  // namespace fleetslam
