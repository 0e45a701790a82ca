#include "core/mapping/grid_raster.h"

#include <cmath>
#include <sstream>

#include "core/common/option_checks.h"

namespace fleetslam {

bool RasterLimits::IsValid(std::string* error) const {
  return OptionChecks(error).AtLeast("max_cells", max_cells, 1).ok();
}

StatusOr<GridRaster> Rasterize(const ProbabilityGrid& grid, const std::optional<WorldRegion>& region,
                               double resolution_m, const RasterLimits& limits) {
  const double native = grid.resolution_m();
  if (!std::isfinite(resolution_m) || resolution_m < 0.0) return InvalidArgument("resolution_m: must be >= 0");
  int64_t factor = 1;
  if (resolution_m > 0.0) {
    const double ratio = resolution_m / native;
    factor = static_cast<int64_t>(std::llround(ratio));
    if (factor < 1 || std::abs(ratio - static_cast<double>(factor)) > 1e-6 * ratio) {
      std::ostringstream m;
      m << "resolution_m: " << resolution_m << " is not an integer multiple (>= 1) of the map's resolution "
        << native;
      return InvalidArgument(m.str());
    }
  }
  CellBounds cells;
  if (region) {
    const WorldRegion& r = *region;
    for (double v : {r.min_x_m, r.min_y_m, r.max_x_m, r.max_y_m}) {
      if (!std::isfinite(v) || std::abs(v) > 1e7) return InvalidArgument("region: bounds must be finite and within 1e7 m");
    }
    if (!(r.max_x_m > r.min_x_m) || !(r.max_y_m > r.min_y_m)) {
      return InvalidArgument("region: needs min_x_m < max_x_m and min_y_m < max_y_m");
    }
    cells.min = grid.CellOf({r.min_x_m, r.min_y_m});
    // The max bound is exclusive: a region ending exactly on a cell edge does not include the next cell.
    cells.max = grid.CellOf({r.max_x_m - 1e-9, r.max_y_m - 1e-9});
  } else {
    const auto known = grid.KnownBounds();
    if (!known) return FailedPrecondition("the map is empty: nothing has been mapped yet");
    cells = *known;
  }
  const int64_t w_native = cells.max.x - cells.min.x + 1;
  const int64_t h_native = cells.max.y - cells.min.y + 1;
  const int64_t width = (w_native + factor - 1) / factor;
  const int64_t height = (h_native + factor - 1) / factor;
  if (static_cast<uint64_t>(width) * static_cast<uint64_t>(height) > limits.max_cells) {
    std::ostringstream m;
    m << "region: " << width << " x " << height << " cells exceed the limit of " << limits.max_cells
      << "; ask for a smaller region or a coarser resolution_m";
    return ResourceExhausted(m.str());
  }
  GridRaster out;
  out.resolution_m = native * static_cast<double>(factor);
  out.origin_x_m = static_cast<double>(cells.min.x) * native;
  out.origin_y_m = static_cast<double>(cells.min.y) * native;
  out.width = static_cast<uint32_t>(width);
  out.height = static_cast<uint32_t>(height);
  out.cells.assign(static_cast<std::size_t>(width * height), kUnknownCell);
  for (int64_t row = 0; row < height; ++row) {
    for (int64_t col = 0; col < width; ++col) {
      double best = -1.0;
      for (int64_t dy = 0; dy < factor; ++dy) {
        for (int64_t dx = 0; dx < factor; ++dx) {
          const CellIndex c{cells.min.x + col * factor + dx, cells.min.y + row * factor + dy};
          if (c.x > cells.max.x || c.y > cells.max.y) continue;
          if (const auto p = grid.Probability(c)) best = std::max(best, *p);
        }
      }
      if (best >= 0.0) {
        out.cells[static_cast<std::size_t>(row * width + col)] = static_cast<uint8_t>(std::lround(best * 100.0));
      }
    }
  }
  return out;
}

}  // namespace fleetslam
