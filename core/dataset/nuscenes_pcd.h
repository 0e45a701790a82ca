// nuScenes radar point clouds: PCD v0.7, ASCII header, `DATA binary`, one little-endian record per point
// with the 18 fields x y z dyn_prop id rcs vx vy vx_comp vy_comp is_quality_valid ambig_state x_rms y_rms
// invalid_state pdh0 vx_rms vy_rms (43 bytes). Exactly POINTS records are read: the files end in padding.
//
// Each point becomes a RadarDetection in the sensor frame (x boresight, y left): range and azimuth from x, y
// (z is 0 in these files), RCS, and the range rate as the raw relative velocity (vx, vy) projected on the
// line of sight, (vx x + vy y) / range. That is the interpretation the data supports: for clusters the
// sensor flags stationary, it matches -(v_s . u) of the radar's ground-truth velocity (seed 003 eq. 4.14)
// with a median error of 0.02 m/s, while (vx, vy) read as a full velocity vector does not (errors ~1 m/s).
// All 18 fields are kept in RadarDetection::ars408 (rms codes converted with ars408::QualityRmsFromCode).
// The per-detection rms fields of RadarDetection are left 0 (the mount's defaults apply).
#pragma once

#include <string>
#include <string_view>

#include "core/common/status.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

// One ARS 408 cluster at (x, y, z) in its radar's frame as a RadarDetection, as described above (also used by
// the CSV sweeps of nuscenes_sweeps_reader.h).
RadarDetection Ars408Detection(double x_m, double y_m, double z_m, double rcs_dbsm, const Ars408Cluster& cluster);

// `what` names the source in error messages (e.g. the file name).
StatusOr<RadarScan> ParseNuScenesRadarPcd(std::string_view bytes, const std::string& sensor_id,
                                          const std::string& what);

// Reads and parses a file; NOT_FOUND when it cannot be opened.
StatusOr<RadarScan> ReadNuScenesRadarPcd(const std::string& path, const std::string& sensor_id);

}  // namespace fleetslam
