#include "core/optimization/odometry_initialization.h"

#include <algorithm>
#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

namespace fleetslam {
namespace {

struct Neighbour {
  PoseGraphNodeId id;
  std::size_t edge;
  bool forward;  // the edge goes from the current node to the neighbour
};

template <typename Pose, typename Edge>
Status Chain(const std::vector<Edge>& edges, std::map<PoseGraphNodeId, Pose>* poses) {
  if (edges.empty()) return Status::Ok();
  std::unordered_map<PoseGraphNodeId, std::vector<Neighbour>> adjacency;
  PoseGraphNodeId root = edges.front().from_id;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    adjacency[edges[k].from_id].push_back({edges[k].to_id, k, true});
    adjacency[edges[k].to_id].push_back({edges[k].from_id, k, false});
    root = std::min({root, edges[k].from_id, edges[k].to_id});
  }
  const auto existing_root = poses->find(root);
  const Pose root_pose = existing_root != poses->end() ? existing_root->second : Pose();

  // 0-1 BFS: distance = number of non-odometry edges on the path from the root.
  std::unordered_map<PoseGraphNodeId, int> distance;
  std::unordered_map<PoseGraphNodeId, Pose> result;
  std::deque<PoseGraphNodeId> queue = {root};
  distance[root] = 0;
  result[root] = root_pose;
  std::unordered_map<PoseGraphNodeId, bool> done;
  while (!queue.empty()) {
    const PoseGraphNodeId current = queue.front();
    queue.pop_front();
    if (done[current]) continue;
    done[current] = true;
    for (const Neighbour& n : adjacency[current]) {
      const Edge& edge = edges[n.edge];
      const bool odometry = IsOdometryEdge(edge.from_id, edge.to_id);
      const int d = distance[current] + (odometry ? 0 : 1);
      const auto it = distance.find(n.id);
      if (it != distance.end() && it->second <= d) continue;
      distance[n.id] = d;
      result[n.id] = result[current] * (n.forward ? edge.T_from_to : edge.T_from_to.inverse());
      if (odometry) {
        queue.push_front(n.id);
      } else {
        queue.push_back(n.id);
      }
    }
  }
  if (result.size() != adjacency.size()) {
    for (const auto& [id, unused] : adjacency) {
      if (result.count(id) == 0) {
        return FailedPrecondition("pose graph is not connected: node " + std::to_string(id) +
                                  " cannot be reached from node " + std::to_string(root) + " (" +
                                  std::to_string(adjacency.size() - result.size()) + " nodes unreachable)");
      }
    }
  }
  for (const auto& [id, pose] : result) (*poses)[id] = pose;
  return Status::Ok();
}

}  // namespace

Status InitializeByChainingOdometry(PoseGraphData* graph) {
  if (graph->dimension == 2) return Chain(graph->edges_2d, &graph->poses_2d);
  return Chain(graph->edges_3d, &graph->poses_3d);
}

}  // namespace fleetslam
