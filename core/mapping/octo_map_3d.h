// The 3D occupancy of one map: an OctoMap octree (Hornung et al. 2013, "OctoMap: an efficient probabilistic
// 3D mapping framework based on octrees") holding log-odds per voxel, updated by the binary Bayes filter of
// seed 003 section 4.1.1 (eq. 4.4: l_t = l_{t-1} + log(p / (1 - p)), prior l_0 = 0) with clamping, and a
// ray-cast sensor model: the voxel of each end point gets p_hit, the voxels the ray crossed get p_miss.
// Within one cloud a voxel that is an end point of any ray counts as hit only (OctoMap's insertPointCloud).
//
// All coordinates are in the map's world frame (local ENU, metres). OctoMap addresses voxels with 16-bit keys
// centred on the origin, so the map covers |x|, |y|, |z| < 32768 * resolution_m (6.5 km at 0.2 m); end points
// outside that cube are skipped and counted.
//
// Not thread-safe: the engine guards each map's OctoMap3d with the map's mutex.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace octomap {
class OcTree;
}

namespace fleetslam {

struct OctoMap3dOptions {
  double resolution_m = 0.2;   // voxel edge
  double max_range_m = 80.0;   // longer rays are cut here: free up to max_range_m, no hit
  double p_hit = 0.7;          // occupancy probability of a ray's end voxel (> 0.5)
  double p_miss = 0.4;         // occupancy probability of a voxel a ray crossed (< 0.5)
  // Clamping keeps voxels able to change their mind (seed 003 section 4.2.1; OctoMap's defaults).
  double clamp_min_probability = 0.1192;
  double clamp_max_probability = 0.971;

  bool IsValid(std::string* error) const;
};

// What one insertion did.
struct OctoInsertCounts {
  std::size_t points_inserted = 0;
  std::size_t points_out_of_bounds = 0;  // end (or cut end) outside the octree's cube, or origin outside it
};

class OctoMap3d {
 public:
  explicit OctoMap3d(const OctoMap3dOptions& options);  // options must be valid
  ~OctoMap3d();
  OctoMap3d(OctoMap3d&&) noexcept;
  OctoMap3d& operator=(OctoMap3d&&) noexcept;

  // Casts one ray per point from the sensor origin, both in the world frame (metres).
  OctoInsertCounts InsertPointCloud(const Eigen::Vector3d& origin_world_m,
                                    const std::vector<Eigen::Vector3d>& points_world_m);

  // Occupancy probability of the voxel holding `p_world_m`; nullopt when it was never observed (or lies
  // outside the octree's cube).
  std::optional<double> OccupancyProbability(const Eigen::Vector3d& p_world_m) const;
  // OctoMap's occupancy test (probability >= 0.5); false for free and unknown voxels.
  bool IsOccupied(const Eigen::Vector3d& p_world_m) const;

  // The OctoMap binary file (`.bt`: maximum-likelihood occupancy, what octovis and octomap_server read).
  // The tree itself keeps its log-odds (OcTree::writeBinary would first reduce it to maximum likelihood).
  std::string WriteBinary() const;
  // The tree with its log-odds (OctoMap's tree data without a header, as in `.ot` files), for saving the
  // server's state; Restore reads it back into a map of the same resolution (INVALID_ARGUMENT when the data is
  // not a tree). Lossless, unlike the `.bt` file.
  std::string WriteTreeData() const;
  Status Restore(const std::string& tree_data);

  bool empty() const;
  std::size_t node_count() const;
  std::size_t MemoryBytes() const;
  double resolution_m() const { return options_.resolution_m; }
  const OctoMap3dOptions& options() const { return options_; }

 private:
  OctoMap3dOptions options_;
  std::unique_ptr<octomap::OcTree> tree_;
};

}  // namespace fleetslam
