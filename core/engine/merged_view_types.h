// The values of a merged view (merged_view.h) and its collision warnings (collision_warning.h): what one vehicle
// contributes, and what the view holds. Plain structs; docs/fleet.md "Merged views" explains them, and the API
// (proto/fleetslam/v1/service.proto, GetMergedViewResponse) carries every field.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/engine/trajectory_builder.h"
#include "core/io/tum_trajectory.h"
#include "core/mapping/grid_raster.h"
#include "core/mapping/live_grid.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

// What a merged view reads of one vehicle: what its pipeline published after its latest processed message
// (VehiclePipeline::Surroundings), so that the parts belong together.
struct VehicleSurroundings {
  StampedPose2d pose;    // T_world_vehicle (the map's world frame) at the vehicle's latest stamp
  VehicleMotion motion;  // at pose.stamp_ns
  // The live grid's window in the grid's own frame, shared (immutable; null before the first radar cycle).
  std::shared_ptr<const LiveGridWindow> live_grid;
  Rigid2d T_world_grid;              // where that frame is in the world (the continuous frame, docs/frames.md)
  std::vector<WorldObject> objects;  // the moving objects of the latest radar cycle, world frame
};

// One vehicle of the ego's map as the merged view takes it.
struct MergedViewSource {
  std::string vehicle_id;
  std::string frame = "pending";                    // MergeStatusInfo::frame: only "map" vehicles are merged
  bool restored = false;                            // restored from a saved state: it has no live surroundings
  std::optional<VehicleSurroundings> surroundings;  // nullopt before its first processed message
};

// An object of the view, in the ego's vehicle frame at the ego's stamp.
struct MergedObject {
  std::string source_vehicle_id;  // whose sensors saw it; for a vehicle of the fleet, that vehicle itself
  uint64_t object_id = 0;         // the source's track id (ObjectTracker ids start at 1); 0: the source vehicle
  bool is_vehicle = false;        // a vehicle of the fleet, placed by its own pose
  int64_t observed_stamp_ns = 0;
  double age_s = 0.0;    // ego stamp - observed stamp; negative when observed after the ego's stamp
  Rigid2d T_ego_object;  // predicted to the ego's stamp (constant velocity); heading kept
  Eigen::Vector2d velocity_ego_mps = Eigen::Vector2d::Zero();  // over ground, ego axes
  double length_m = 0.0, width_m = 0.0;
  Eigen::Matrix4d covariance_ego = Eigen::Matrix4d::Zero();  // of (x, y, v_x, v_y), ego axes, at the ego's stamp
  std::vector<std::string> also_seen_by;                     // other vehicles whose object was associated with this one
  bool seen_by_ego = false;                                  // the ego's own radars see it too
};

enum class LeftOutReason : uint8_t {
  kNotInMapFrame,  // in its own frame (not merged yet) or pending (world alignment undecided)
  kNoData,         // nothing processed yet, or restored from a saved state
  kStale,          // its latest data is further than the stale horizon from the ego's stamp
  kOutsideRadius,  // predicted outside the view's square
};
const char* LeftOutReasonName(LeftOutReason reason);  // "not_in_map_frame", "no_data", "stale", "outside_radius"

struct LeftOutVehicle {
  std::string vehicle_id;
  LeftOutReason reason = LeftOutReason::kNoData;
  std::string detail;  // "stale: 3.2 s old (horizon 1.0 s)"
};

// A vehicle whose data is in the view (the ego first).
struct MergedVehicle {
  std::string vehicle_id;
  int64_t stamp_ns = 0;
  double age_s = 0.0;
  bool grid_fused = false;  // its live grid is in the view's grid (it has one, not older than the horizon)
  std::size_t objects = 0;  // its objects in the view, associated ones included, itself excluded
};

enum class WarningLevel : uint8_t { kNone, kCaution, kWarning };
const char* WarningLevelName(WarningLevel level);  // "none", "caution", "warning"

// The forward-collision assessment of one object ahead of the ego in its corridor (collision_warning.h).
struct CollisionWarning {
  std::size_t object_index = 0;  // into MergedView::objects
  std::string source_vehicle_id;
  uint64_t object_id = 0;
  double gap_m = 0.0;              // g_ij: ego front bumper to the object's nearest point, along the ego's x axis
  double closing_speed_mps = 0.0;  // v_i - v_j along the ego's x axis
  std::optional<double> time_to_collision_s;  // seed 001 eq. 13; nullopt when not closing
  double safe_gap_m = 0.0;                    // r_ij, seed 001 eq. 15; 0 when not closing
  WarningLevel level = WarningLevel::kNone;
  bool occluded_from_ego = false;  // only other vehicles see it
};

struct MergedView {
  std::string ego_vehicle_id;
  std::string map_id;
  int64_t stamp_ns = 0;                                        // the ego's latest stamp: everything is predicted to it
  Rigid2d T_world_ego;                                         // the ego's pose in its map's world frame at stamp_ns
  Eigen::Vector2d ego_velocity_mps = Eigen::Vector2d::Zero();  // over ground, ego axes
  double ego_yaw_rate_radps = 0.0;  // the corridor of the warnings follows the turn (collision_warning.h)
  double radius_m = 0.0;
  // Ego vehicle frame (x forward, y left), the square [-radius_m, radius_m]^2 at the live grid's resolution
  // (origin = its lower-left corner); the fused occupancy of the merged vehicles' live grids.
  GridRaster grid;
  std::vector<MergedObject> objects;       // nearest first
  std::vector<CollisionWarning> warnings;  // soonest first
  std::vector<MergedVehicle> vehicles;
  std::vector<LeftOutVehicle> left_out;
  std::size_t stale_objects = 0;  // objects of merged vehicles left out for being older than the horizon
};

}  // namespace fleetslam
