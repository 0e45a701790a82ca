// The merged view of one ego vehicle (seed 001 section 4.1, eq. 6-7; section 5.2, the all-around view): the
// ego's live surroundings fused with what the other vehicles of its map see now, in the ego's vehicle frame at
// the ego's latest stamp, with the forward collision warnings of section 5.1 (collision_warning.h).
//
// Frames: a vehicle in its map's frame (MergeStatusInfo::frame "map": the map's root, GNSS-aligned, merged by
// place recognition, localising) has its poses, objects and live grid placed in the map's world frame, so the
// relative pose q_ij of eq. 7 is T_ego_world * T_world_j. A vehicle in its own or a pending frame has no q_ij yet
// and is left out, saying so.
//
// Time: the view's stamp t_e is the ego's latest pose's. Each vehicle's pose (at its own latest stamp) and each
// object (at its radar cycle's stamp) is predicted to t_e at constant velocity, p + v (t_e - t), heading kept.
// Data further than stale_horizon_s from t_e is left out: a whole vehicle when its pose is, else a grid or an
// object alone.
//
// Grid: the square [-R, R]^2 of the ego frame at the live grid's resolution. Every cell centre is looked up
// (nearest cell) in the live grid of each merged vehicle, the ego's included, and their log-odds are summed:
// the binary Bayes rule (seed 003 eq. 4.4) with each vehicle's grid an independent observation, clamped to the
// live grid's log-odds bounds. A cell no grid knows (|l| < 0.05 in each, as LiveGrid::Raster) is unknown. Grids
// are static evidence: not predicted; each forgets with its own half-life (seed 000 eq. 6).
//
// Objects: each merged vehicle's tracked objects, and the other vehicles themselves (source = themselves: the
// leader string of section 4.1, so a follower sees the car ahead of the car ahead). Covariance of
// (x, y, v_x, v_y): a track's is its tracker's state covariance (core/radar/object_tracker.h); a vehicle's is
// vehicle_position_stddev_m on position (the map pose has no covariance published) with its EKF's velocity
// covariance. The prediction adds white-noise acceleration: P' = F P F^T + Q (acceleration_stddev_mps2). The
// observers' own pose uncertainty is not added.
// Association: objects of different vehicles within association_gate_m of each other (after prediction) are one
// object: two tracks by their centres, a track and a vehicle by the track's distance to the vehicle's box (a
// radar's track of a car is its near face). A vehicle's own pose wins over any track of it, otherwise the
// freshest observation is kept; the other vehicles are named in also_seen_by. Two vehicles never associate;
// other vehicles' tracks of the ego are dropped (they are the ego).
#pragma once

#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/engine/collision_warning.h"
#include "core/engine/merged_view_types.h"
#include "core/mapping/live_grid.h"

namespace fleetslam {

// Section `engine.merged_view` (config/server.yaml).
struct MergedViewOptions {
  double stale_horizon_s = 1.0;
  double max_radius_m = 200.0;            // the largest radius a request may ask for (a 2000 x 2000 grid at 0.2 m)
  double association_gate_m = 3.0;        // distance within which two vehicles' objects are one
  double acceleration_stddev_mps2 = 3.0;  // white-noise acceleration of the prediction (the tracker's own)
  double vehicle_position_stddev_m = 0.5;
  // The body every vehicle is taken to have (the API's Vehicle has no dimensions): its box as an object, and
  // the ego's front bumper (center_offset + length / 2 ahead of the rear axle) for the gaps.
  double vehicle_length_m = 4.6;
  double vehicle_width_m = 1.8;
  double vehicle_center_offset_m = 1.4;  // box centre ahead of the rear axle (the vehicle frame's origin)
  CollisionWarningOptions warnings;
  // Warnings assessed by the engine for its listeners (Subscribe, `fleetslam run`'s warnings.json): every
  // warning_interval_s of each vehicle's data time (0: never), over objects within warning_radius_m.
  double warning_interval_s = 0.1;
  double warning_radius_m = 100.0;

  bool IsValid(std::string* error) const;
};

// OK for a radius in (0, options.max_radius_m], else INVALID_ARGUMENT naming the limit.
Status CheckMergedViewRadius(double radius_m, const MergedViewOptions& options);

// Whether a view fuses the live grids (GetMergedView) or has only objects and warnings (no grid: the engine's
// periodic warnings).
enum class MergedViewGrid : uint8_t { kFused, kNone };

// The view around `ego` of the vehicles `others` (the ego's map's other vehicles, any frame), radius_m the
// half side of its square. INVALID_ARGUMENT as CheckMergedViewRadius; FAILED_PRECONDITION
// when the ego is not in its map's frame or has no pose. `grid` gives the output resolution and log-odds bounds.
StatusOr<MergedView> BuildMergedView(const MergedViewSource& ego, const std::vector<MergedViewSource>& others,
                                     double radius_m, const MergedViewOptions& options, const LiveGridOptions& grid,
                                     MergedViewGrid grid_mode = MergedViewGrid::kFused);

}  // namespace fleetslam
