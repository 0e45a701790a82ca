#include "core/boundaries/edge_map.h"

#include <algorithm>
#include <cmath>

#include "core/common/option_checks.h"
#include "core/mapping/probability_grid.h"

namespace fleetslam {

// Above 0.5 (log-odds 0, a cell never seen): an unknown cell is not occupied.
bool EdgeMapOptions::IsValid(std::string* error) const {
  return OptionChecks(error).InOpen("occupied_probability", occupied_probability, 0.5, 1.0).ok();
}

std::vector<Eigen::Vector2d> EdgePoints(const LiveGrid& grid, const Eigen::Vector2d& centre, double radius_m,
                                        const EdgeMapOptions& o) {
  std::vector<Eigen::Vector2d> out;
  const CellBounds w = grid.window();
  const CellIndex c = grid.CellOf(centre);
  const int64_t r = static_cast<int64_t>(std::ceil(radius_m / grid.resolution_m()));
  const int64_t x0 = std::max(w.min.x, c.x - r - 1), x1 = std::min(w.max.x, c.x + r + 1);
  const int64_t y0 = std::max(w.min.y, c.y - r - 1), y1 = std::min(w.max.y, c.y + r + 1);
  if (x1 - x0 < 2 || y1 - y0 < 2) return out;
  const int64_t nx = x1 - x0 + 1, ny = y1 - y0 + 1;
  const float occ_log_odds = ProbabilityToLogOdds(o.occupied_probability);
  std::vector<uint8_t> occupied(static_cast<std::size_t>(nx * ny));
  for (int64_t y = 0; y < ny; ++y)
    for (int64_t x = 0; x < nx; ++x) occupied[static_cast<std::size_t>(y * nx + x)] = grid.LogOdds({x0 + x, y0 + y}) >= occ_log_odds;
  const auto occ = [&](int64_t x, int64_t y) { return occupied[static_cast<std::size_t>(y * nx + x)] != 0; };
  const double r2 = radius_m * radius_m;
  for (int64_t y = 1; y + 1 < ny; ++y) {
    for (int64_t x = 1; x + 1 < nx; ++x) {
      if (!occ(x, y) || (occ(x - 1, y) && occ(x + 1, y) && occ(x, y - 1) && occ(x, y + 1))) continue;
      const Eigen::Vector2d q = grid.CellCenter({x0 + x, y0 + y});
      if ((q - centre).squaredNorm() <= r2) out.push_back(q);
    }
  }
  return out;
}

double LoneHitEdgeSeconds(const LiveGridOptions& grid, const EdgeMapOptions& edges) {
  if (!(edges.occupied_probability < grid.sensor.p_hit)) return 0.0;
  const double peak = ProbabilityToLogOdds(grid.sensor.p_hit);
  const double threshold = std::max(1e-6, static_cast<double>(ProbabilityToLogOdds(edges.occupied_probability)));
  return grid.half_life_s * std::log2(peak / threshold);
}

}  // namespace fleetslam
