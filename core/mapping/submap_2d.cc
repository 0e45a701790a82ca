#include "core/mapping/submap_2d.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace fleetslam {

Submap2d::Submap2d(int index, const Rigid2d& T_local_submap, const ProbabilityGridOptions& grid_options)
    : index_(index), T_local_submap_(T_local_submap), grid_(grid_options) {}

Submap2d::Submap2d(int index, const Rigid2d& T_local_submap, ProbabilityGrid grid, int num_scans)
    : index_(index), T_local_submap_(T_local_submap), grid_(std::move(grid)), num_scans_(num_scans), finished_(true) {}

void Submap2d::InsertRays(const std::vector<Ray>& rays_local, const RayInsertionOptions& insertion) {
  const Rigid2d T_submap_local = T_local_submap_.inverse();
  std::vector<Ray> rays_submap = rays_local;
  for (Ray& r : rays_submap) {
    r.origin_m = T_submap_local * r.origin_m;
    r.hit_m = T_submap_local * r.hit_m;
  }
  ::fleetslam::InsertRays(rays_submap, insertion, &grid_);
  ++num_scans_;
}

bool SubmapOptions::IsValid(std::string* error) const {
  if (scans_per_submap < 2 || scans_per_submap % 2 != 0) {
    *error = "scans_per_submap: must be even and >= 2";
    return false;
  }
  if (!(grid.resolution_m > 0.0)) {
    *error = "resolution_m: must be > 0";
    return false;
  }
  return true;
}

ActiveSubmaps2d::Insertion ActiveSubmaps2d::InsertScan(const Rigid2d& T_local_scan, const std::vector<Ray>& rays_local,
                                                       const RayInsertionOptions& insertion) {
  Insertion out;
  const int half = options_.scans_per_submap / 2;
  if (active_.empty() || active_.back()->num_scans() >= half) {
    active_.push_back(std::make_shared<Submap2d>(next_index_++, T_local_scan, options_.grid));
    out.started = active_.back();
  }
  for (const auto& submap : active_) {
    submap->InsertRays(rays_local, insertion);
    out.inserted_into.push_back(submap);
  }
  if (active_.front()->num_scans() >= options_.scans_per_submap) {
    active_.front()->Finish();
    out.finished.push_back(active_.front());
    active_.erase(active_.begin());
  }
  return out;
}

std::vector<std::shared_ptr<const Submap2d>> ActiveSubmaps2d::FinishAll() {
  std::vector<std::shared_ptr<const Submap2d>> out;
  for (const auto& submap : active_) {
    submap->Finish();
    out.push_back(submap);
  }
  active_.clear();
  return out;
}

std::optional<CellBounds> AddSubmapToGrid(const ProbabilityGrid& submap_grid, const Rigid2d& T_world_submap,
                                          ProbabilityGrid* grid_world) {
  const double res_s = submap_grid.resolution_m();
  const int64_t n = submap_grid.tile_size_cells();
  const int64_t nw = grid_world->tile_size_cells();
  const float lo_clamp = grid_world->min_log_odds(), hi_clamp = grid_world->max_log_odds();
  const Rigid2d T_submap_world = T_world_submap.inverse();
  std::optional<CellBounds> touched;
  // Tile by tile: the world cells over the tile's rotated footprint whose centres fall back into this tile
  // take its value, so every world cell is decided by exactly one submap tile, with no per-cell lookup.
  submap_grid.ForEachTile([&](const CellIndex& first, const float* log_odds) {
    const Eigen::Vector2d lo_s(static_cast<double>(first.x) * res_s, static_cast<double>(first.y) * res_s);
    const Eigen::Vector2d hi_s = lo_s + Eigen::Vector2d::Constant(static_cast<double>(n) * res_s);
    Eigen::Vector2d lo_w = T_world_submap * lo_s, hi_w = lo_w;
    for (const Eigen::Vector2d& c : {Eigen::Vector2d(hi_s.x(), lo_s.y()), Eigen::Vector2d(lo_s.x(), hi_s.y()), hi_s}) {
      const Eigen::Vector2d w = T_world_submap * c;
      lo_w = lo_w.cwiseMin(w);
      hi_w = hi_w.cwiseMax(w);
    }
    const CellIndex min = grid_world->CellOf(lo_w), max = grid_world->CellOf(hi_w);
    float* world_tile = nullptr;  // the world tile of the previous cell, reused along a row
    CellIndex world_first{0, 0};
    for (int64_t y = min.y; y <= max.y; ++y) {
      for (int64_t x = min.x; x <= max.x; ++x) {
        const CellIndex cell{x, y};
        const CellIndex c = submap_grid.CellOf(T_submap_world * grid_world->CellCenter(cell));
        const int64_t ix = c.x - first.x, iy = c.y - first.y;
        if (ix < 0 || iy < 0 || ix >= n || iy >= n) continue;  // another tile's
        const float v = log_odds[iy * n + ix];
        if (std::isnan(v)) continue;
        if (!world_tile || x < world_first.x || x >= world_first.x + nw || y < world_first.y || y >= world_first.y + nw) {
          world_tile = grid_world->MutableTile(cell, &world_first);
        }
        float& w = world_tile[(y - world_first.y) * nw + (x - world_first.x)];
        w = std::clamp((std::isnan(w) ? 0.0f : w) + v, lo_clamp, hi_clamp);
        if (!touched) {
          touched = CellBounds{cell, cell};
        } else {
          touched->min = {std::min(touched->min.x, x), std::min(touched->min.y, y)};
          touched->max = {std::max(touched->max.x, x), std::max(touched->max.y, y)};
        }
      }
    }
  });
  return touched;
}

}  // namespace fleetslam
