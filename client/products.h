// The files a mapping run leaves for users and other tools, written the same way by `fleetslam export`
// (from a server) and `fleetslam run` (offline): map.png, map.pgm + map.yaml (ROS map_server),
// trajectory_<vehicle>.tum, summary.json.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/status.h"
#include "core/io/tum_trajectory.h"
#include "core/mapping/grid_raster.h"

namespace fleetslam {

using Trajectories = std::map<std::string, std::vector<StampedPose2d>>;

// Creates `dir` if needed and writes map.png, map.pgm, map.yaml.
Status WriteMapProducts(const std::string& dir, const GridRaster& map);
// Writes trajectory_<vehicle>.tum for each vehicle.
Status WriteTrajectoryProducts(const std::string& dir, const Trajectories& trajectories);
Status WriteJson(const std::string& path, const nlohmann::json& json);

// Writes a PGM map to `pgm_path` and its map_server YAML beside it (same name, .yaml).
Status WritePgmWithYaml(const std::string& pgm_path, const GridRaster& map);

}  // namespace fleetslam
