// Road boundaries in a map's world frame, fused over frames, passes and vehicles.
//
// Every frame of every vehicle contributes, per side, the point of its boundary beside the vehicle (s = 0
// of the path frame) when that frame measured the boundary. A point
// - that lies beyond an end of a fused line, within max_gap_m along its direction and fuse_radius_m across
//   it, extends the line (a new vertex once it is vertex_spacing_m past the end, else it is averaged into the
//   end vertex);
// - that lies within fuse_radius_m of a vertex of a line running the same way (either direction: a boundary
//   seen from the other carriageway is the same line) is averaged into that vertex, weighted by confidence;
// - otherwise starts a new line.
// So a second pass or a second vehicle along the same road refines the lines the first one made, instead
// of adding copies.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/boundaries/road_boundary_tracker.h"
#include "core/mapping/grid_raster.h"

namespace fleetslam {

struct BoundaryMapOptions {
  double fuse_radius_m = 0.75;
  double fuse_angle_rad = 0.35;
  double vertex_spacing_m = 2.0;
  double max_gap_m = 15.0;
  double min_confidence = 0.5;  // m(C1) of the frame's evidence

  bool IsValid(std::string* error) const;
};

struct FusedBoundary {
  uint64_t id = 0;
  std::vector<Eigen::Vector2d> points_world;
  std::vector<double> weight;        // per vertex: summed confidence
  std::vector<uint32_t> observations;  // per vertex
  BoundaryMass mass;                 // of the latest observation
  std::set<std::string> vehicles;    // who saw it
};

class BoundaryMap {
 public:
  explicit BoundaryMap(const BoundaryMapOptions& options = {}) : options_(options) {}

  void Add(const std::string& vehicle_id, const BoundaryFrameResult& frame);
  // Lines with at least one vertex inside `region` (all when nullopt).
  std::vector<FusedBoundary> Query(const std::optional<WorldRegion>& region) const;
  std::size_t size() const { return lines_.size(); }

  // Every line, and the id the next new line gets: what a saved state keeps (engine_state.h).
  const std::vector<FusedBoundary>& lines() const { return lines_; }
  uint64_t next_id() const { return next_id_; }
  // Replaces the lines with saved ones; `next_id` must exceed every saved line's id.
  void Restore(std::vector<FusedBoundary> lines, uint64_t next_id) {
    lines_ = std::move(lines);
    next_id_ = next_id;
  }

 private:
  void AddPoint(const std::string& vehicle_id, const Eigen::Vector2d& p, const Eigen::Vector2d& direction, double weight,
                const BoundaryMass& mass);

  BoundaryMapOptions options_;
  std::vector<FusedBoundary> lines_;
  uint64_t next_id_ = 1;
};

}  // namespace fleetslam
