#include "core/eval/map_metrics.h"

#include <cmath>

#include "core/common/math.h"

namespace fleetslam {
namespace {

// Marks every cell within `radius` cells (Chebyshev) of a set cell.
std::vector<uint8_t> Dilate(const std::vector<uint8_t>& mask, uint32_t w, uint32_t h, int radius) {
  std::vector<uint8_t> out(mask.size(), 0);
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      if (!mask[static_cast<std::size_t>(y) * w + x]) continue;
      for (int dy = -radius; dy <= radius; ++dy) {
        for (int dx = -radius; dx <= radius; ++dx) {
          const int64_t xx = static_cast<int64_t>(x) + dx, yy = static_cast<int64_t>(y) + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          out[static_cast<std::size_t>(yy) * w + static_cast<std::size_t>(xx)] = 1;
        }
      }
    }
  }
  return out;
}

}  // namespace

void SampleSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step_m, std::vector<Eigen::Vector2d>* out) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
  for (int i = 0; i <= n; ++i) out->push_back(a + (b - a) * (static_cast<double>(i) / n));
}

void SampleCircle(const Eigen::Vector2d& c, double r, double step_m, std::vector<Eigen::Vector2d>* out) {
  const int n = std::max(8, static_cast<int>(std::ceil(2.0 * kPi * r / step_m)));
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    out->push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
}

StatusOr<MapMetrics> EvaluateMap(const GridRaster& est, const std::vector<Eigen::Vector2d>& reference_points_m,
                                 const MapMetricsOptions& options) {
  if (est.width == 0 || est.height == 0) return InvalidArgument("the estimated map is empty");
  if (!(options.tolerance_m >= 0.0)) return InvalidArgument("tolerance_m: must be >= 0");
  const uint32_t w = est.width, h = est.height;
  std::vector<uint8_t> ref(est.cells.size(), 0), occ(est.cells.size(), 0);
  for (const auto& p : reference_points_m) {
    const double fx = std::floor((p.x() - est.origin_x_m) / est.resolution_m);
    const double fy = std::floor((p.y() - est.origin_y_m) / est.resolution_m);
    if (fx < 0 || fy < 0 || fx >= w || fy >= h) continue;
    ref[static_cast<std::size_t>(fy) * w + static_cast<std::size_t>(fx)] = 1;
  }
  for (std::size_t i = 0; i < est.cells.size(); ++i) {
    occ[i] = est.cells[i] != kUnknownCell && est.cells[i] >= options.occupied_percent;
  }
  const int radius = static_cast<int>(std::ceil(options.tolerance_m / est.resolution_m - 1e-9));
  const auto ref_near = Dilate(ref, w, h, radius);
  const auto occ_near = Dilate(occ, w, h, radius);
  MapMetrics m;
  std::size_t true_pos_est = 0, true_pos_ref = 0;
  for (std::size_t i = 0; i < est.cells.size(); ++i) {
    if (occ[i]) {
      ++m.estimated_occupied;
      if (ref_near[i]) ++true_pos_est;
    }
    if (ref[i]) {
      ++m.reference_cells;
      // Observed: the cell itself or one within the tolerance is known in the estimate.
      bool observed = est.cells[i] != kUnknownCell;
      if (!observed && occ_near[i]) observed = true;
      if (observed) {
        ++m.reference_observed;
        if (occ_near[i]) ++true_pos_ref;
      }
    }
  }
  m.precision = m.estimated_occupied ? static_cast<double>(true_pos_est) / static_cast<double>(m.estimated_occupied) : 0.0;
  m.recall = m.reference_observed ? static_cast<double>(true_pos_ref) / static_cast<double>(m.reference_observed) : 0.0;
  m.f1 = (m.precision + m.recall) > 0 ? 2.0 * m.precision * m.recall / (m.precision + m.recall) : 0.0;
  m.observed_fraction =
      m.reference_cells ? static_cast<double>(m.reference_observed) / static_cast<double>(m.reference_cells) : 0.0;
  return m;
}

}  // namespace fleetslam
