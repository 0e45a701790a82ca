#include "core/engine/pose_graph_export.h"

#include <map>

#include "core/engine/trajectory_graph.h"
#include "core/optimization/g2o_io.h"

namespace fleetslam {

std::string FormatMapPoseGraphs(const std::string& map_id,
                                const std::vector<std::pair<std::string, PoseGraphData>>& graphs) {
  std::string out = "# fleetslam pose graph of map " + map_id + ": trajectory nodes and submap origins (VERTEX_SE2), "
                    "EKF, scan-match and loop-closure factors (EDGE_SE2); GNSS priors are not included\n";
  PoseGraphNodeId next_id = 0;
  for (const auto& [vehicle_id, data] : graphs) {
    // Consecutive ids over the file: trajectory nodes first, then submaps, in id order.
    std::map<PoseGraphNodeId, PoseGraphNodeId> renumber;
    for (const auto& [id, pose] : data.poses_2d) renumber[id] = next_id++;
    PoseGraphData renumbered;
    for (const auto& [id, pose] : data.poses_2d) renumbered.poses_2d[renumber[id]] = pose;
    for (PoseGraphEdge2d e : data.edges_2d) {
      e.from_id = renumber[e.from_id];
      e.to_id = renumber[e.to_id];
      renumbered.edges_2d.push_back(e);
    }
    for (PoseGraphNodeId id : data.fixed_ids) renumbered.fixed_ids.insert(renumber[id]);
    std::size_t trajectory_nodes = 0;
    for (const auto& [id, pose] : data.poses_2d) trajectory_nodes += id < TrajectoryGraph::kSubmapIdOffset ? 1 : 0;
    if (!data.poses_2d.empty()) {
      const PoseGraphNodeId first = renumber.begin()->second;
      out += "# vehicle " + vehicle_id + ": trajectory nodes " + std::to_string(first) + ".." +
             std::to_string(first + static_cast<PoseGraphNodeId>(trajectory_nodes) - 1) + ", submaps " +
             std::to_string(first + static_cast<PoseGraphNodeId>(trajectory_nodes)) + ".." +
             std::to_string(next_id - 1) + "\n";
    }
    out += FormatG2o(renumbered);
  }
  return out;
}

}  // namespace fleetslam
