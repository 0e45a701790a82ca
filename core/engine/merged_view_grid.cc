#include "core/engine/merged_view_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace fleetslam {
namespace {

constexpr float kKnownLogOdds = 0.05f;  // LiveGrid::Raster's threshold of an unknown cell

// Adds one grid's known cells to `sum` (n x n cells from `origin_m` at `resolution_m` in the ego frame).
void Accumulate(const PlacedLiveGrid& g, const Rigid2d& T_world_ego, double origin_m, double resolution_m, int n,
                std::vector<float>* sum, std::vector<uint8_t>* known) {
  const LiveGridWindow& w = *g.window;
  if (w.size_cells == 0) return;
  // Window coordinates (in cells) of an ego-frame point: u = (T_grid_ego * p) / res_w - min, affine in p.
  const Rigid2d T_grid_ego = g.T_world_grid.inverse() * T_world_ego;
  const Eigen::Matrix2d A = T_grid_ego.rotation() / w.resolution_m;
  const Eigen::Vector2d b = T_grid_ego.translation() / w.resolution_m -
                            Eigen::Vector2d(static_cast<double>(w.min.x), static_cast<double>(w.min.y));
  // The output cells the window can reach: its corners in the ego frame, bounded.
  const Rigid2d T_ego_grid = T_grid_ego.inverse();
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (const int ci : {0, 1}) {
    for (const int cj : {0, 1}) {
      const Eigen::Vector2d corner_grid =
          w.resolution_m * Eigen::Vector2d(static_cast<double>(w.min.x + ci * w.size_cells),
                                           static_cast<double>(w.min.y + cj * w.size_cells));
      const Eigen::Vector2d c = T_ego_grid * corner_grid;
      lo_x = std::min(lo_x, c.x()), hi_x = std::max(hi_x, c.x());
      lo_y = std::min(lo_y, c.y()), hi_y = std::max(hi_y, c.y());
    }
  }
  const auto cell_range = [&](double lo, double hi, int* first, int* last) {
    *first = std::max(0, static_cast<int>(std::floor((lo - origin_m) / resolution_m)));
    *last = std::min(n - 1, static_cast<int>(std::floor((hi - origin_m) / resolution_m)));
  };
  int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
  cell_range(lo_x, hi_x, &c0, &c1);
  cell_range(lo_y, hi_y, &r0, &r1);
  const double size = static_cast<double>(w.size_cells);
  const Eigen::Vector2d step_col = A.col(0) * resolution_m;
  for (int r = r0; r <= r1; ++r) {
    const Eigen::Vector2d p0(origin_m + (c0 + 0.5) * resolution_m, origin_m + (r + 0.5) * resolution_m);
    Eigen::Vector2d u = A * p0 + b;
    float* sum_row = sum->data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(n);
    uint8_t* known_row = known->data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(n);
    for (int c = c0; c <= c1; ++c, u += step_col) {
      if (!(u.x() >= 0.0 && u.y() >= 0.0 && u.x() < size && u.y() < size)) continue;
      const float l = w.at(static_cast<int>(u.x()), static_cast<int>(u.y()));
      if (std::abs(l) < kKnownLogOdds) continue;
      sum_row[c] += l;
      known_row[c] = 1;
    }
  }
}

}  // namespace

GridRaster FuseLiveGrids(const std::vector<PlacedLiveGrid>& grids, const Rigid2d& T_world_ego, double radius_m,
                         const LiveGridOptions& options) {
  const double res = options.resolution_m;
  const int n = std::max(1, static_cast<int>(std::ceil(2.0 * radius_m / res - 1e-9)));
  GridRaster r;
  r.resolution_m = res;
  r.origin_x_m = r.origin_y_m = -0.5 * n * res;
  r.width = r.height = static_cast<uint32_t>(n);
  const std::size_t cells = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  std::vector<float> sum(cells, 0.0f);
  std::vector<uint8_t> known(cells, 0);
  for (const PlacedLiveGrid& g : grids) Accumulate(g, T_world_ego, r.origin_x_m, res, n, &sum, &known);
  r.cells.assign(cells, kUnknownCell);
  for (std::size_t k = 0; k < cells; ++k) {
    if (!known[k]) continue;
    const float l = std::clamp(sum[k], options.min_log_odds, options.max_log_odds);
    const float p = 1.0f - 1.0f / (1.0f + std::exp(l));
    r.cells[k] = static_cast<uint8_t>(std::lround(100.0f * p));
  }
  return r;
}

}  // namespace fleetslam
