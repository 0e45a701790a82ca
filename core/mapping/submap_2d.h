// Submaps (issue "SLAM core", grids; Hess et al. 2016, section III): a trajectory is covered by overlapping
// local log-odds grids, each with its own pose in the pose graph, so the map can follow the optimised poses
// without re-inserting every scan.
//
// Scheme (Cartographer's): every submap receives `scans_per_submap` consecutive scans and a new one starts
// every scans_per_submap / 2 scans, so two submaps are active at a time and each scan goes into both. The
// older active submap holds more data and is the scan-matching target. Submap k covers scans
// [k * half, k * half + scans_per_submap) with half = scans_per_submap / 2; the even-numbered submaps
// therefore partition the trajectory's scans, and the global map is their sum (AddSubmapToGrid), each scan
// counted once.
//
// A submap's grid is in its own frame: its origin is the pose of its first scan, T_local_submap in the local
// SLAM frame. A finished submap never changes again and may be shared read-only across threads.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/mapping/probability_grid.h"
#include "core/mapping/ray_insertion.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

class Submap2d {
 public:
  Submap2d(int index, const Rigid2d& T_local_submap, const ProbabilityGridOptions& grid_options);
  // A finished submap as a saved state holds it (engine_state.h): its grid as it was, at T_local_submap.
  Submap2d(int index, const Rigid2d& T_local_submap, ProbabilityGrid grid, int num_scans);

  int index() const { return index_; }
  const Rigid2d& T_local_submap() const { return T_local_submap_; }
  const ProbabilityGrid& grid() const { return grid_; }  // submap frame
  int num_scans() const { return num_scans_; }
  bool finished() const { return finished_; }
  // True for the submaps that together hold every scan once (see the header comment).
  bool in_map_partition() const { return index_ % 2 == 0; }

  // Rays in the local SLAM frame; moved into the submap frame and inserted.
  void InsertRays(const std::vector<Ray>& rays_local, const RayInsertionOptions& insertion);
  void Finish() { finished_ = true; }

 private:
  int index_;
  Rigid2d T_local_submap_;
  ProbabilityGrid grid_;
  int num_scans_ = 0;
  bool finished_ = false;
};

// A finished submap at its pose in a map's world frame.
struct WorldSubmap {
  std::shared_ptr<const Submap2d> submap;
  Rigid2d T_world_submap;
};

// One vehicle's finished submap at its pose in a world frame: another vehicle's submap to match against (a merge
// target, core/merging; a peer of fleet closures, core/engine/trajectory_graph.h).
struct VehicleSubmap {
  std::string vehicle_id;
  std::shared_ptr<const Submap2d> submap;
  Rigid2d T_world_submap;
};

struct SubmapOptions {
  int scans_per_submap = 40;  // even; a new submap starts every scans_per_submap / 2 scans
  ProbabilityGridOptions grid;

  bool IsValid(std::string* error) const;
};

// The two active submaps of one trajectory.
class ActiveSubmaps2d {
 public:
  explicit ActiveSubmaps2d(const SubmapOptions& options) : options_(options) {}

  struct Insertion {
    std::vector<std::shared_ptr<const Submap2d>> inserted_into;  // the active submaps the scan went into
    std::vector<std::shared_ptr<const Submap2d>> finished;       // submaps this scan completed
    std::shared_ptr<const Submap2d> started;                     // a submap this scan started, if any
  };
  // Inserts one scan taken at T_local_scan (its rays in the local frame). A new submap starts at the scan's
  // pose when one is due.
  Insertion InsertScan(const Rigid2d& T_local_scan, const std::vector<Ray>& rays_local,
                       const RayInsertionOptions& insertion);

  // The scan-matching target: the older active submap (nullptr before the first scan).
  // The trajectory ends: every active submap is finished (oldest first) and none is active any more.
  std::vector<std::shared_ptr<const Submap2d>> FinishAll();

  const Submap2d* matching_submap() const { return active_.empty() ? nullptr : active_.front().get(); }
  const std::vector<std::shared_ptr<Submap2d>>& active() const { return active_; }
  int num_submaps() const { return next_index_; }

 private:
  SubmapOptions options_;
  std::vector<std::shared_ptr<Submap2d>> active_;  // oldest first, at most two
  int next_index_ = 0;
};

// Adds the submap's log-odds to `grid_world` at T_world_submap: every world cell whose centre falls on a
// known submap cell receives that cell's log-odds (nearest cell; clamped by the world grid). Returns the
// world cells touched, nullopt for an empty submap.
std::optional<CellBounds> AddSubmapToGrid(const ProbabilityGrid& submap_grid, const Rigid2d& T_world_submap,
                                          ProbabilityGrid* grid_world);

}  // namespace fleetslam
