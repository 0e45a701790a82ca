#include "core/sensor/rig.h"

#include <cmath>
#include <set>

#include "core/common/identifier.h"
#include "core/common/math.h"

namespace fleetslam {
namespace {

Status CheckFinite(const std::string& field, double v) {
  if (!std::isfinite(v)) return InvalidArgument(field + ": must be finite");
  return Status::Ok();
}

Status CheckRange(const std::string& field, double v, double lo, double hi) {
  FLEETSLAM_RETURN_IF_ERROR(CheckFinite(field, v));
  if (v < lo || v > hi) {
    return InvalidArgument(field + ": " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "]");
  }
  return Status::Ok();
}

Status CheckPose(const std::string& field, const Eigen::Isometry3d& T) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (!std::isfinite(T.matrix()(i, j))) return InvalidArgument(field + ": must be finite");
    }
  }
  if (T.translation().norm() > 100.0) {
    return InvalidArgument(field + ".translation_m: more than 100 m from the vehicle origin");
  }
  return Status::Ok();
}

Status ValidateRadarMount(const std::string& f, const RadarMount& m) {
  FLEETSLAM_RETURN_IF_ERROR(ValidateIdentifier(f + ".sensor_id", m.sensor_id));
  if (m.model == RadarModel::kUnspecified) return InvalidArgument(f + ".model: must be set");
  FLEETSLAM_RETURN_IF_ERROR(CheckPose(f + ".T_vehicle_sensor", m.T_vehicle_sensor));
  if (!(m.azimuth_fov_rad > 0.0)) return InvalidArgument(f + ".azimuth_fov_rad: must be > 0");
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".azimuth_fov_rad", m.azimuth_fov_rad, 0.0, 2.0 * kPi + 1e-9));
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".elevation_fov_rad", m.elevation_fov_rad, 0.0, kPi));
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".min_range_m", m.min_range_m, 0.0, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".max_range_m", m.max_range_m, 0.0, 1000.0));
  if (!(m.max_range_m > m.min_range_m)) return InvalidArgument(f + ".max_range_m: must exceed min_range_m");
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".cycle_time_s", m.cycle_time_s, 0.0, 10.0));
  if (!(m.cycle_time_s > 0.0)) return InvalidArgument(f + ".cycle_time_s: must be > 0");
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".range_rms_m", m.range_rms_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".azimuth_rms_rad", m.azimuth_rms_rad, 0.0, kPi));
  FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".range_rate_rms_mps", m.range_rate_rms_mps, 0.0, 100.0));
  return Status::Ok();
}

}  // namespace

const char* RadarModelName(RadarModel model) {
  switch (model) {
    case RadarModel::kUnspecified: return "unspecified";
    case RadarModel::kGenericRange: return "generic_range";
    case RadarModel::kContinentalArs408: return "continental_ars408";
    case RadarModel::kDelphiSrr: return "delphi_srr";
    case RadarModel::kGenericRadar: return "generic_radar";
  }
  return "unknown";
}

const RadarMount* SensorRig::FindRadar(const std::string& sensor_id) const {
  for (const auto& r : radars) {
    if (r.sensor_id == sensor_id) return &r;
  }
  return nullptr;
}

const PointCloudMount* SensorRig::FindPointCloud(const std::string& sensor_id) const {
  for (const auto& p : point_clouds) {
    if (p.sensor_id == sensor_id) return &p;
  }
  return nullptr;
}

Status ValidateVehicleDescription(const VehicleDescription& v) {
  FLEETSLAM_RETURN_IF_ERROR(ValidateIdentifier("vehicle.vehicle_id", v.vehicle_id));
  FLEETSLAM_RETURN_IF_ERROR(ValidateIdentifier("vehicle.fleet_id", v.fleet_id));
  FLEETSLAM_RETURN_IF_ERROR(ValidateIdentifier("vehicle.map_id", v.map_id));
  if (v.rig.radars.empty() && v.rig.point_clouds.empty()) {
    return InvalidArgument("vehicle.rig: needs at least one radar or point-cloud sensor");
  }
  std::set<std::string> ids;
  for (std::size_t i = 0; i < v.rig.radars.size(); ++i) {
    const std::string f = "vehicle.rig.radars[" + std::to_string(i) + "]";
    FLEETSLAM_RETURN_IF_ERROR(ValidateRadarMount(f, v.rig.radars[i]));
    if (!ids.insert(v.rig.radars[i].sensor_id).second) {
      return InvalidArgument(f + ".sensor_id: \"" + v.rig.radars[i].sensor_id + "\" used twice in the rig");
    }
  }
  for (std::size_t i = 0; i < v.rig.point_clouds.size(); ++i) {
    const std::string f = "vehicle.rig.point_clouds[" + std::to_string(i) + "]";
    const auto& p = v.rig.point_clouds[i];
    FLEETSLAM_RETURN_IF_ERROR(ValidateIdentifier(f + ".sensor_id", p.sensor_id));
    FLEETSLAM_RETURN_IF_ERROR(CheckPose(f + ".T_vehicle_sensor", p.T_vehicle_sensor));
    FLEETSLAM_RETURN_IF_ERROR(CheckRange(f + ".max_range_m", p.max_range_m, 0.0, 1000.0));
    if (!(p.max_range_m > 0.0)) return InvalidArgument(f + ".max_range_m: must be > 0");
    if (std::string e; p.synthetic_scan && !p.synthetic_scan->IsValid(&e)) {
      return InvalidArgument(f + ".synthetic_scan." + e);
    }
    if (!ids.insert(p.sensor_id).second) {
      return InvalidArgument(f + ".sensor_id: \"" + p.sensor_id + "\" used twice in the rig");
    }
  }
  for (int i = 0; i < 3; ++i) {
    FLEETSLAM_RETURN_IF_ERROR(CheckRange("vehicle.rig.gnss_antenna_vehicle_m", v.rig.gnss_antenna_vehicle_m[i],
                                         -100.0, 100.0));
  }
  return Status::Ok();
}

}  // namespace fleetslam
