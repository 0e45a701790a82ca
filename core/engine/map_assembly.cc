#include "core/engine/map_assembly.h"

#include <algorithm>

namespace fleetslam {

void VehicleMapPart::AddNodes(const std::vector<TrajectoryGraphNodeInput>& nodes) {
  for (const TrajectoryGraphNodeInput& input : nodes) {
    RecentNode r;
    r.index = input.node.index;
    r.T_local_node = input.node.T_local_node;
    r.rays_node = input.node.rays_node;
    for (const auto& i : input.node.insertions) {
      if (i.submap_index % 2 == 0) r.partition_submap = i.submap_index;
    }
    recent_.push_back(std::move(r));
    for (const auto& f : input.node.finished) {
      if (!f->in_map_partition()) continue;
      finished_.push_back(f);
      recent_.erase(std::remove_if(recent_.begin(), recent_.end(),
                                   [&](const RecentNode& n) { return n.partition_submap == f->index(); }),
                    recent_.end());
    }
  }
}

void VehicleMapPart::AddTo(const RayInsertionOptions& insertion, ProbabilityGrid* grid) const {
  if (!snapshot_.started) return;
  for (const auto& submap : finished_) {
    const auto solved = snapshot_.T_world_submap.find(submap->index());
    const Rigid2d T_world_submap =
        solved != snapshot_.T_world_submap.end() ? solved->second : snapshot_.T_world_local * submap->T_local_submap();
    AddSubmapToGrid(submap->grid(), T_world_submap, grid);
  }
  for (const auto& node : recent_) {
    const auto n = static_cast<std::size_t>(node.index);
    const Rigid2d T_world_node =
        n < snapshot_.T_world_node.size() ? snapshot_.T_world_node[n] : snapshot_.T_world_local * node.T_local_node;
    std::vector<Ray> rays = *node.rays_node;
    for (Ray& r : rays) {
      r.origin_world_m = T_world_node * r.origin_world_m;
      r.hit_world_m = T_world_node * r.hit_world_m;
    }
    InsertRays(rays, insertion, grid);
  }
}

}  // namespace fleetslam
