// The simulator's ground truth file (JSON), written by `fleetslam sim --truth` and read by `fleetslam eval`:
//   {"scenario": "...", "seed": N,
//    "vehicles": {"<id>": {"poses": [[stamp_ns, x_m, y_m, yaw_rad], ...]}},
//    "walls": [[ax, ay, bx, by], ...], "poles": [[x, y, radius_m], ...],
//    "road_boundaries": [[[x, y], ...], ...]}           (world frame, metres; boundaries may be empty)
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/eval/boundary_metrics.h"
#include "core/io/tum_trajectory.h"
#include "tools/sim/world.h"

namespace fleetslam::sim {

struct Truth {
  std::string scenario;
  uint64_t seed = 0;
  std::map<std::string, std::vector<StampedPose2d>> poses;
  World world;
  std::vector<Polyline> road_boundaries;

  // Points on every true surface, every `step_m`, for map scoring.
  std::vector<Eigen::Vector2d> SurfacePoints(double step_m) const;
};

Status WriteTruth(const std::string& path, const Truth& truth);
StatusOr<Truth> ReadTruth(const std::string& path);
// True if the file looks like a truth file (JSON object), as opposed to a TUM trajectory.
bool IsTruthFile(const std::string& path);

}  // namespace fleetslam::sim
