#include "core/merging/submap_points.h"

#include <cmath>
#include <map>
#include <utility>

namespace fleetslam {

std::vector<Eigen::Vector2d> OccupiedCellCenters(const ProbabilityGrid& grid, double min_probability) {
  // log-odds threshold: p >= min_probability  <=>  l >= log(p / (1 - p)).
  const double p = std::min(std::max(min_probability, 1e-6), 1.0 - 1e-6);
  const float min_log_odds = static_cast<float>(std::log(p / (1.0 - p)));
  const int64_t n = grid.tile_size_cells();
  std::vector<Eigen::Vector2d> out;
  grid.ForEachTile([&](const CellIndex& first, const float* log_odds) {
    for (int64_t iy = 0; iy < n; ++iy) {
      for (int64_t ix = 0; ix < n; ++ix) {
        const float l = log_odds[iy * n + ix];
        if (!std::isnan(l) && l >= min_log_odds) out.push_back(grid.CellCenter({first.x + ix, first.y + iy}));
      }
    }
  });
  return out;
}

std::vector<Eigen::Vector2d> DecimatePoints(const std::vector<Eigen::Vector2d>& points_m, double voxel_m,
                                            std::size_t max_points) {
  std::map<std::pair<int64_t, int64_t>, std::pair<Eigen::Vector2d, int>> voxels;
  for (const Eigen::Vector2d& p : points_m) {
    const auto key = std::make_pair(static_cast<int64_t>(std::floor(p.x() / voxel_m)),
                                    static_cast<int64_t>(std::floor(p.y() / voxel_m)));
    auto [it, inserted] = voxels.try_emplace(key, Eigen::Vector2d::Zero(), 0);
    it->second.first += p;
    ++it->second.second;
  }
  std::vector<Eigen::Vector2d> means;
  means.reserve(voxels.size());
  for (const auto& [key, sum] : voxels) means.push_back(sum.first / sum.second);
  if (max_points == 0 || means.size() <= max_points) return means;
  std::vector<Eigen::Vector2d> out;
  out.reserve(max_points);
  const double stride = static_cast<double>(means.size()) / static_cast<double>(max_points);
  for (std::size_t k = 0; k < max_points; ++k) out.push_back(means[static_cast<std::size_t>(static_cast<double>(k) * stride)]);
  return out;
}

}  // namespace fleetslam
