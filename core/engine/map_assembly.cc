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
    AddFinishedSubmaps(input.node.finished);
  }
}

void VehicleMapPart::AddFinishedSubmaps(const std::vector<std::shared_ptr<const Submap2d>>& submaps) {
  for (const auto& f : submaps) {
    if (!f->in_map_partition()) continue;
    finished_.push_back(f);
    recent_.erase(std::remove_if(recent_.begin(), recent_.end(),
                                 [&](const RecentNode& n) { return n.partition_submap == f->index(); }),
                  recent_.end());
  }
}

VehicleMapPart VehicleMapPart::Frozen(const std::vector<WorldSubmap>& submaps, const std::vector<WorldNodeRays>& nodes) {
  VehicleMapPart part;
  part.snapshot_.started = true;  // T_world_local = identity: the stored poses are world poses
  for (const WorldSubmap& s : submaps) {
    part.finished_.push_back(s.submap);
    part.snapshot_.T_world_submap[s.submap->index()] = s.T_world_submap;
  }
  for (const WorldNodeRays& n : nodes) part.recent_.push_back({n.index, -1, n.T_world_node, n.rays_node});
  return part;
}

Rigid2d VehicleMapPart::WorldPose(const std::shared_ptr<const Submap2d>& submap) const {
  const auto solved = snapshot_.T_world_submap.find(submap->index());
  return solved != snapshot_.T_world_submap.end() ? solved->second : snapshot_.T_world_local * submap->T_local_submap();
}

Rigid2d VehicleMapPart::WorldPose(const RecentNode& node) const {
  const auto n = static_cast<std::size_t>(node.index);
  return n < snapshot_.T_world_node.size() ? snapshot_.T_world_node[n] : snapshot_.T_world_local * node.T_local_node;
}

std::vector<WorldSubmap> VehicleMapPart::WorldSubmaps() const {
  std::vector<WorldSubmap> out;
  if (!snapshot_.started) return out;
  for (const auto& submap : finished_) out.push_back({submap, WorldPose(submap)});
  return out;
}

std::vector<WorldNodeRays> VehicleMapPart::WorldRecentNodes() const {
  std::vector<WorldNodeRays> out;
  if (!snapshot_.started) return out;
  for (const auto& node : recent_) out.push_back({node.index, WorldPose(node), node.rays_node});
  return out;
}

void VehicleMapPart::AddTo(const RayInsertionOptions& insertion, ProbabilityGrid* grid) const {
  if (!snapshot_.started) return;
  for (const auto& submap : finished_) AddSubmapToGrid(submap->grid(), WorldPose(submap), grid);
  for (const auto& node : recent_) {
    const Rigid2d T_world_node = WorldPose(node);
    std::vector<Ray> rays_world = *node.rays_node;
    for (Ray& r : rays_world) {
      r.origin_m = T_world_node * r.origin_m;
      r.hit_m = T_world_node * r.hit_m;
    }
    InsertRays(rays_world, insertion, grid);
  }
}

}  // namespace fleetslam
