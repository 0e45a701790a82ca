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
  const auto cell_of = [grid](const Eigen::Vector2d& p) { return grid->CellOf(p); };
  for (const Ray& ray : rays) {
    TraceRay(ray, options, grid->resolution_m(), cell_of, [&](const CellIndex& cell, float update) {
      grid->AddLogOdds(cell, update);
      Extend(cell, &touched);
    });
  }
  return touched;
}

}  // namespace fleetslam
