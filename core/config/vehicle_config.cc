#include "core/config/vehicle_config.h"

#include <fstream>
#include <sstream>

#include "core/config/yaml_section.h"

namespace fleetslam {
namespace {

StatusOr<RadarModel> ParseModel(const std::string& where, const std::string& name) {
  for (RadarModel m : {RadarModel::kGenericRange, RadarModel::kContinentalArs408, RadarModel::kDelphiSrr,
                       RadarModel::kGenericRadar}) {
    if (name == RadarModelName(m)) return m;
  }
  return InvalidArgument(where + ": \"" + name +
                         "\" is not one of generic_range, continental_ars408, delphi_srr, generic_radar");
}

// A mount's T_vehicle_sensor {x_m, y_m, z_m, yaw_rad}; `tilted` also accepts roll_rad and pitch_rad:
// R = Rz(yaw) Ry(pitch) Rx(roll), a positive pitch turning the sensor's x axis down.
Status ReadPose(YamlSection* s, bool tilted, Eigen::Isometry3d* T) {
  auto pose = s->Child("T_vehicle_sensor");
  FLEETSLAM_RETURN_IF_ERROR(pose.status());
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
  FLEETSLAM_RETURN_IF_ERROR(pose->Get("x_m", &x, -100.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(pose->Get("y_m", &y, -100.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(pose->Get("z_m", &z, -100.0, 100.0));
  if (tilted) {
    FLEETSLAM_RETURN_IF_ERROR(pose->Get("roll_rad", &roll, -10.0, 10.0));
    FLEETSLAM_RETURN_IF_ERROR(pose->Get("pitch_rad", &pitch, -10.0, 10.0));
  }
  FLEETSLAM_RETURN_IF_ERROR(pose->Get("yaw_rad", &yaw, -10.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(pose->CheckNoUnknownKeys());
  *T = Eigen::Isometry3d::Identity();
  T->translation() = Eigen::Vector3d(x, y, z);
  T->linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                    .toRotationMatrix();
  return Status::Ok();
}

Status ReadMount(YamlSection s, const std::string& where, RadarMount* m) {
  FLEETSLAM_RETURN_IF_ERROR(s.Get("sensor_id", &m->sensor_id));
  std::string model;
  FLEETSLAM_RETURN_IF_ERROR(s.Get("model", &model));
  auto parsed = ParseModel(where + ".model", model);
  if (!parsed.ok()) return parsed.status();
  m->model = *parsed;
  FLEETSLAM_RETURN_IF_ERROR(ReadPose(&s, /*tilted=*/false, &m->T_vehicle_sensor));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("azimuth_fov_rad", &m->azimuth_fov_rad, 0.0, 7.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("elevation_fov_rad", &m->elevation_fov_rad, 0.0, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("min_range_m", &m->min_range_m, 0.0, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_range_m", &m->max_range_m, 0.0, 1000.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("cycle_time_s", &m->cycle_time_s, 0.0, 10.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("range_rms_m", &m->range_rms_m, 0.0, 100.0));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("azimuth_rms_rad", &m->azimuth_rms_rad, 0.0, 3.2));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("range_rate_rms_mps", &m->range_rate_rms_mps, 0.0, 100.0));
  return s.CheckNoUnknownKeys();
}

// A point-cloud sensor: its pose may be tilted, and its optional synthetic_scan section
// (core/sensor/synthetic_scan_options.h).
Status ReadPointCloudMount(YamlSection s, const std::string& where, PointCloudMount* m) {
  FLEETSLAM_RETURN_IF_ERROR(s.Get("sensor_id", &m->sensor_id));
  FLEETSLAM_RETURN_IF_ERROR(ReadPose(&s, /*tilted=*/true, &m->T_vehicle_sensor));
  FLEETSLAM_RETURN_IF_ERROR(s.Get("max_range_m", &m->max_range_m, 0.0, 1000.0));
  if (s.Raw("synthetic_scan").IsDefined()) {
    auto q = s.Child("synthetic_scan");
    FLEETSLAM_RETURN_IF_ERROR(q.status());
    FLEETSLAM_RETURN_IF_ERROR(q->CheckIsMap());
    SyntheticScanOptions o;  // absent keys keep the seed's values
    FLEETSLAM_RETURN_IF_ERROR(q->Get("window_scans", &o.window_scans, 1, 10000));
    FLEETSLAM_RETURN_IF_ERROR(q->Get("insert_distance_m", &o.insert_distance_m, 0.0, 100.0));
    FLEETSLAM_RETURN_IF_ERROR(q->Get("normal_radius_m", &o.normal_radius_m, 0.0, 10.0));
    FLEETSLAM_RETURN_IF_ERROR(q->Get("max_abs_normal_z", &o.max_abs_normal_z, 0.0, 1.0));
    FLEETSLAM_RETURN_IF_ERROR(q->Get("min_height_m", &o.min_height_m, -100.0, 100.0));
    FLEETSLAM_RETURN_IF_ERROR(q->Get("max_height_m", &o.max_height_m, -100.0, 100.0));
    FLEETSLAM_RETURN_IF_ERROR(q->Get("max_range_m", &o.max_range_m, 0.0, 1000.0));
    FLEETSLAM_RETURN_IF_ERROR(q->Get("angle_bins", &o.angle_bins, 0, 100000));
    FLEETSLAM_RETURN_IF_ERROR(q->Get("range_sigma_m", &o.range_sigma_m, 0.0, 100.0));
    FLEETSLAM_RETURN_IF_ERROR(q->CheckNoUnknownKeys());
    std::string error;
    if (!o.IsValid(&error)) return InvalidArgument(where + ".synthetic_scan." + error);
    m->synthetic_scan = o;
  }
  return s.CheckNoUnknownKeys();
}

// A list of mounts under `key` (absent: none), each read by `read`; errors name the file, line and entry.
template <typename Mount>
Status ReadMountList(const YAML::Node& list, const std::string& file, const std::string& key,
                     Status (*read)(YamlSection, const std::string&, Mount*), std::vector<Mount>* out) {
  if (!list.IsDefined()) return Status::Ok();
  if (!list.IsSequence()) {
    return InvalidArgument(file + ":" + std::to_string(list.Mark().line + 1) + ": " + key + ": expected a list");
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    YamlSection s(list[i], file, where);
    FLEETSLAM_RETURN_IF_ERROR(s.CheckIsMap());
    Mount m;
    FLEETSLAM_RETURN_IF_ERROR(read(s, file + ": " + where, &m));
    out->push_back(std::move(m));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<VehicleDescription> ParseVehicleYaml(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return InvalidArgument(file + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  VehicleDescription v;
  YamlSection top(root, file, "");
  FLEETSLAM_RETURN_IF_ERROR(top.CheckIsMap());
  FLEETSLAM_RETURN_IF_ERROR(top.Get("vehicle_id", &v.vehicle_id));
  FLEETSLAM_RETURN_IF_ERROR(top.Get("map_id", &v.map_id));
  FLEETSLAM_RETURN_IF_ERROR(top.Get("fleet_id", &v.fleet_id));
  const YAML::Node radars = top.Raw("radars");
  const YAML::Node point_clouds = top.Raw("point_clouds");
  const YAML::Node antenna = top.Raw("gnss_antenna_vehicle_m");
  FLEETSLAM_RETURN_IF_ERROR(top.CheckNoUnknownKeys());
  if (v.fleet_id.empty()) v.fleet_id = kDefaultFleetId;
  if (antenna.IsDefined()) {
    if (!antenna.IsSequence() || antenna.size() != 3) {
      return InvalidArgument(file + ":" + std::to_string(antenna.Mark().line + 1) +
                             ": gnss_antenna_vehicle_m: expected [x, y, z]");
    }
    for (std::size_t i = 0; i < 3; ++i) {
      try {
        v.rig.gnss_antenna_vehicle_m[static_cast<int>(i)] = antenna[i].as<double>();
      } catch (const YAML::Exception&) {
        return InvalidArgument(file + ":" + std::to_string(antenna.Mark().line + 1) +
                               ": gnss_antenna_vehicle_m: expected three numbers");
      }
    }
  }
  FLEETSLAM_RETURN_IF_ERROR(ReadMountList(radars, file, "radars", ReadMount, &v.rig.radars));
  FLEETSLAM_RETURN_IF_ERROR(ReadMountList(point_clouds, file, "point_clouds", ReadPointCloudMount, &v.rig.point_clouds));
  FLEETSLAM_RETURN_IF_ERROR(ValidateVehicleDescription(v).WithContext(file));
  return v;
}

StatusOr<VehicleDescription> LoadVehicleYaml(const std::string& path) {
  std::ifstream f(path);
  if (!f) return NotFound("vehicle file " + path + " cannot be read");
  std::stringstream buffer;
  buffer << f.rdbuf();
  return ParseVehicleYaml(buffer.str(), path);
}

}  // namespace fleetslam
