// A map's pose graphs as one g2o file (fleetslam export-pose-graph, ExportPoseGraph): each vehicle's
// trajectory nodes and submap origins renumbered consecutively over the file, in the order given.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/optimization/pose_graph_data.h"

namespace fleetslam {

// `graphs`: (vehicle id, its graph with TrajectoryGraph's ids) in file order. Each vehicle with nodes gets a
// comment line naming it and its trajectory-node and submap id ranges.
std::string FormatMapPoseGraphs(const std::string& map_id,
                                const std::vector<std::pair<std::string, PoseGraphData>>& graphs);

}  // namespace fleetslam
