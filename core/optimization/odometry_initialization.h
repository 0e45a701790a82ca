// Initial poses for an edges-only pose graph by composing measurements along a spanning tree.
//
// The tree is grown from the smallest node id (placed at its existing pose, else at the origin) with a 0-1
// breadth-first search in which odometry edges (i, i+1) cost 0 and every other edge 1: where the odometry
// chain is complete this is exactly "chaining odometry", T_world_{i+1} = T_world_i * Z_{i,i+1}, and other
// edges (loop closures) only bridge gaps in it. Reversed edges (i+1, i) are inverted.
#pragma once

#include "core/common/status.h"
#include "core/optimization/pose_graph_data.h"

namespace fleetslam {

// Replaces the poses of every node named by an edge (and keeps the root's pose if it had one).
// FAILED_PRECONDITION if some node cannot be reached from the root (a disconnected graph has no unique
// solution, whatever the initialisation).
Status InitializeByChainingOdometry(PoseGraphData* graph);

}  // namespace fleetslam
