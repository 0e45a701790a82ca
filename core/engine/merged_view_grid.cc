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
  // Window coordinates in 32.32 fixed point, stepped exactly along a row: X(c) = X0 + c DX. The columns whose
  // cell lies in [0, size) follow from integer division, so the loop needs no bounds test. (Rounding DX to
  // 2^-32 cells moves a sample by under 1e-6 cells over a row.)
  constexpr double kOne = 4294967296.0;  // 2^32
  const int64_t end_fixed = static_cast<int64_t>(w.size_cells) << 32;
  const auto floor_div = [](int64_t a, int64_t d) { return a >= 0 ? a / d : -((-a + d - 1) / d); };  // d > 0
  const auto columns = [&](int64_t x0, int64_t dx, int64_t* first, int64_t* last) {
    if (dx == 0) {
      if (x0 < 0 || x0 >= end_fixed) *first = 1, *last = 0;  // none
    } else if (dx > 0) {
      *first = std::max(*first, -floor_div(x0, dx));
      *last = std::min(*last, floor_div(end_fixed - 1 - x0, dx));
    } else {
      *first = std::max(*first, -floor_div(end_fixed - 1 - x0, -dx));
      *last = std::min(*last, floor_div(x0, -dx));
    }
  };
  const Eigen::Vector2d step_col = A.col(0) * resolution_m;
  const auto dx = static_cast<int64_t>(std::llround(step_col.x() * kOne));
  const auto dy = static_cast<int64_t>(std::llround(step_col.y() * kOne));
  const auto size_u = static_cast<std::size_t>(w.size_cells);
  for (int r = r0; r <= r1; ++r) {
    const Eigen::Vector2d u0 =
        A * Eigen::Vector2d(origin_m + (c0 + 0.5) * resolution_m, origin_m + (r + 0.5) * resolution_m) + b;
    const auto x0 = static_cast<int64_t>(std::llround(u0.x() * kOne)),
               y0 = static_cast<int64_t>(std::llround(u0.y() * kOne));
    int64_t first = 0, last = c1 - c0;
    columns(x0, dx, &first, &last);
    columns(y0, dy, &first, &last);
    float* sum_row = sum->data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(n) + c0;
    uint8_t* known_row = known->data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(n) + c0;
    int64_t x = x0 + first * dx, y = y0 + first * dy;
    for (int64_t c = first; c <= last; ++c, x += dx, y += dy) {
      const float l = w.log_odds[static_cast<std::size_t>(y >> 32) * size_u + static_cast<std::size_t>(x >> 32)];
      const bool is_known = std::abs(l) >= kKnownLogOdds;
      sum_row[c] += is_known ? l : 0.0f;
      known_row[c] |= static_cast<uint8_t>(is_known);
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
    r.cells[k] = static_cast<uint8_t>(100.0f * p + 0.5f);  // p in [0, 1]: rounded
  }
  return r;
}

}  // namespace fleetslam
