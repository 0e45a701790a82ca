// Translation between the API's protobuf messages (fleetslam.v1) and core types. Structural problems that
// only exist in the wire format (an unset oneof, a non-unit quaternion) are reported here with the field's
// path; value rules live in core/ (sensor/rig.h, sensor/message_validation.h).
// Uses protobuf only (no gRPC), so the offline runner and tools share it with the server.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "core/common/status.h"
#include "core/engine/engine_listener.h"
#include "core/engine/engine_options.h"
#include "core/engine/engine_types.h"
#include "core/engine/merged_view_types.h"
#include "core/engine/trajectory_builder.h"
#include "core/io/tum_trajectory.h"
#include "core/mapping/grid_raster.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"
#include "fleetslam/v1/geometry.pb.h"
#include "fleetslam/v1/map.pb.h"
#include "fleetslam/v1/service.pb.h"
#include "fleetslam/v1/sensors.pb.h"
#include "fleetslam/v1/vehicle.pb.h"

namespace fleetslam {

StatusOr<VehicleDescription> FromProto(const v1::Vehicle& vehicle);
v1::Vehicle ToProto(const VehicleDescription& vehicle);

StatusOr<SensorMessage> FromProto(const v1::SensorMessage& message);
v1::SensorMessage ToProto(const SensorMessage& message);

GeodeticOrigin FromProto(const v1::GeodeticPoint& point);
// A RegisterVehicleRequest: the vehicle and, when given, the origin of a new map (checked: latitude, longitude
// in range, altitude finite).
struct VehicleRegistration {
  VehicleDescription vehicle;
  std::optional<GeodeticOrigin> map_origin;
};
StatusOr<VehicleRegistration> FromProto(const v1::RegisterVehicleRequest& request);
v1::GeodeticPoint ToProto(const GeodeticOrigin& origin);

// 3D poses. An all-zero rotation reads as the identity; otherwise it must be a unit quaternion (within 1e-3).
// `field` names the pose in error messages.
StatusOr<Eigen::Isometry3d> PoseFromProto(const std::string& field, const v1::Pose3D& pose);
v1::Pose3D PoseToProto(const Eigen::Isometry3d& pose);

v1::Pose2D ToProto(const Rigid2d& pose);
Rigid2d FromProto(const v1::Pose2D& pose);

WorldRegion FromProto(const v1::Region2D& region);
v1::Region2D ToProto(const WorldRegion& region);

v1::OccupancyGrid ToProto(const GridRaster& raster, bool with_cells);
GridRaster FromProto(const v1::OccupancyGrid& grid);

v1::DynamicObject ToProto(const WorldObject& object);

// Merged views (map.proto MergedObject, CollisionWarning; service.proto GetMergedViewResponse document the fields).
v1::MergedObject ToProto(const MergedObject& object);
v1::CollisionWarning ToProto(const CollisionWarning& warning);
v1::LeftOutVehicle ToProto(const LeftOutVehicle& vehicle);
v1::MergedVehicle ToProto(const MergedVehicle& vehicle);
v1::GetMergedViewResponse ToProto(const MergedView& view);  // the grid with its cells
v1::WarningLevel ToProto(WarningLevel level);
// Subscribe's warning update: the cooperative warnings at CAUTION or above and the objects they name.
v1::WarningUpdate ToWarningUpdate(const WarningEvent& event);

// Status: every field of the engine's status structs, translated here and nowhere else (service.proto's
// VehicleStatus and MapStatus document them; `fleetslam status --json` prints these messages).
v1::MergeStatus ToProto(const MergeStatusInfo& merge);
v1::VehicleStatus ToProto(const VehicleStatusInfo& info);
v1::MapStatus ToProto(const MapStatusInfo& info);
v1::RadarFrontendCounters ToProto(const TrajectoryBuilderCounters& counters);
v1::PoseGraphCounters ToProto(const TrajectoryGraphCounters& counters);
v1::LocalSlamCounters ToProto(const LocalSlamCounters& counters);
v1::PointCloudMapCounters ToProto(const PointCloudMapCounters& counters);

// Road boundaries (map.proto RoadBoundary documents the fields). A vehicle's boundary keeps its side,
// lateral distance and per-segment confidence; a fused map line gets side UNSPECIFIED, per-vertex
// observations, its vehicles, and per segment the smaller of its end vertices' mean confidence
// (weight / observations).
v1::RoadBoundary ToProto(const BoundaryEstimate& boundary);
v1::RoadBoundary ToProto(const FusedBoundary& boundary);
v1::RoadBoundaryCounters ToProto(const RoadBoundaryCounters& counters);  // status, as above

}  // namespace fleetslam
