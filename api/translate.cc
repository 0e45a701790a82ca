#include "api/translate.h"

#include <algorithm>
#include <cmath>

namespace fleetslam {

StatusOr<Eigen::Isometry3d> PoseFromProto(const std::string& field, const v1::Pose3D& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const auto& t = p.translation_m();
  T.translation() = Eigen::Vector3d(t.x(), t.y(), t.z());
  if (!T.translation().allFinite()) return InvalidArgument(field + ".translation_m: must be finite");
  if (p.has_rotation()) {
    const auto& q = p.rotation();
    Eigen::Quaterniond quat(q.w(), q.x(), q.y(), q.z());
    const double norm = quat.norm();
    if (!std::isfinite(norm)) return InvalidArgument(field + ".rotation: must be finite");
    if (norm == 0.0) {
      quat = Eigen::Quaterniond::Identity();  // an all-zero rotation is read as the identity (documented)
    } else if (std::abs(norm - 1.0) > 1e-3) {
      return InvalidArgument(field + ".rotation: quaternion norm " + std::to_string(norm) + " is not 1");
    }
    T.linear() = quat.normalized().toRotationMatrix();
  }
  return T;
}

v1::Pose3D PoseToProto(const Eigen::Isometry3d& T) {
  v1::Pose3D p;
  p.mutable_translation_m()->set_x(T.translation().x());
  p.mutable_translation_m()->set_y(T.translation().y());
  p.mutable_translation_m()->set_z(T.translation().z());
  const Eigen::Quaterniond q(T.rotation());
  p.mutable_rotation()->set_w(q.w());
  p.mutable_rotation()->set_x(q.x());
  p.mutable_rotation()->set_y(q.y());
  p.mutable_rotation()->set_z(q.z());
  return p;
}

namespace {

RadarModel ModelFromProto(v1::RadarModel m) {
  switch (m) {
    case v1::RADAR_MODEL_GENERIC_RANGE: return RadarModel::kGenericRange;
    case v1::RADAR_MODEL_CONTINENTAL_ARS408: return RadarModel::kContinentalArs408;
    case v1::RADAR_MODEL_DELPHI_SRR: return RadarModel::kDelphiSrr;
    case v1::RADAR_MODEL_GENERIC_RADAR: return RadarModel::kGenericRadar;
    default: return RadarModel::kUnspecified;
  }
}

v1::RadarModel ModelToProto(RadarModel m) {
  switch (m) {
    case RadarModel::kGenericRange: return v1::RADAR_MODEL_GENERIC_RANGE;
    case RadarModel::kContinentalArs408: return v1::RADAR_MODEL_CONTINENTAL_ARS408;
    case RadarModel::kDelphiSrr: return v1::RADAR_MODEL_DELPHI_SRR;
    case RadarModel::kGenericRadar: return v1::RADAR_MODEL_GENERIC_RADAR;
    case RadarModel::kUnspecified: break;
  }
  return v1::RADAR_MODEL_UNSPECIFIED;
}

v1::SessionMode ModeToProto(SessionMode mode) {
  return mode == SessionMode::kLocalization ? v1::SESSION_MODE_LOCALIZATION : v1::SESSION_MODE_MAPPING;
}

Ars408Cluster ArsFromProto(const v1::Ars408Cluster& a) {
  Ars408Cluster c;
  c.cluster_id = a.cluster_id();
  c.dyn_prop = a.dyn_prop();
  c.ambig_state = a.ambig_state();
  c.invalid_state = a.invalid_state();
  c.is_quality_valid = a.is_quality_valid();
  c.pdh0 = a.pdh0();
  c.x_rms_m = a.x_rms_m();
  c.y_rms_m = a.y_rms_m();
  c.vx_rms_mps = a.vx_rms_mps();
  c.vy_rms_mps = a.vy_rms_mps();
  c.vx_mps = a.vx_mps();
  c.vy_mps = a.vy_mps();
  c.vx_comp_mps = a.vx_comp_mps();
  c.vy_comp_mps = a.vy_comp_mps();
  return c;
}

void ArsToProto(const Ars408Cluster& c, v1::Ars408Cluster* a) {
  a->set_cluster_id(c.cluster_id);
  a->set_dyn_prop(c.dyn_prop);
  a->set_ambig_state(c.ambig_state);
  a->set_invalid_state(c.invalid_state);
  a->set_is_quality_valid(c.is_quality_valid);
  a->set_pdh0(c.pdh0);
  a->set_x_rms_m(c.x_rms_m);
  a->set_y_rms_m(c.y_rms_m);
  a->set_vx_rms_mps(c.vx_rms_mps);
  a->set_vy_rms_mps(c.vy_rms_mps);
  a->set_vx_mps(c.vx_mps);
  a->set_vy_mps(c.vy_mps);
  a->set_vx_comp_mps(c.vx_comp_mps);
  a->set_vy_comp_mps(c.vy_comp_mps);
}

GnssFixType FixFromProto(v1::GnssFix::FixType t) {
  switch (t) {
    case v1::GnssFix::FIX_TYPE_NONE: return GnssFixType::kNone;
    case v1::GnssFix::FIX_TYPE_SINGLE: return GnssFixType::kSingle;
    case v1::GnssFix::FIX_TYPE_DGPS: return GnssFixType::kDgps;
    case v1::GnssFix::FIX_TYPE_RTK_FLOAT: return GnssFixType::kRtkFloat;
    case v1::GnssFix::FIX_TYPE_RTK_FIXED: return GnssFixType::kRtkFixed;
    default: return GnssFixType::kUnspecified;
  }
}

v1::GnssFix::FixType FixToProto(GnssFixType t) {
  switch (t) {
    case GnssFixType::kNone: return v1::GnssFix::FIX_TYPE_NONE;
    case GnssFixType::kSingle: return v1::GnssFix::FIX_TYPE_SINGLE;
    case GnssFixType::kDgps: return v1::GnssFix::FIX_TYPE_DGPS;
    case GnssFixType::kRtkFloat: return v1::GnssFix::FIX_TYPE_RTK_FLOAT;
    case GnssFixType::kRtkFixed: return v1::GnssFix::FIX_TYPE_RTK_FIXED;
    case GnssFixType::kUnspecified: break;
  }
  return v1::GnssFix::FIX_TYPE_UNSPECIFIED;
}

}  // namespace

StatusOr<VehicleDescription> FromProto(const v1::Vehicle& p) {
  VehicleDescription v;
  v.vehicle_id = p.vehicle_id();
  v.fleet_id = p.fleet_id().empty() ? kDefaultFleetId : p.fleet_id();
  v.map_id = MapIdOrDefault(p.map_id());
  v.mode = p.mode() == v1::SESSION_MODE_LOCALIZATION ? SessionMode::kLocalization : SessionMode::kMapping;
  for (int i = 0; i < p.rig().radars_size(); ++i) {
    const auto& r = p.rig().radars(i);
    const std::string f = "vehicle.rig.radars[" + std::to_string(i) + "]";
    RadarMount m;
    m.sensor_id = r.sensor_id();
    m.model = ModelFromProto(r.model());
    if (m.model == RadarModel::kUnspecified && r.model() != v1::RADAR_MODEL_UNSPECIFIED) {
      return InvalidArgument(f + ".model: unknown value " + std::to_string(r.model()));
    }
    auto T = PoseFromProto(f + ".T_vehicle_sensor", r.t_vehicle_sensor());
    if (!T.ok()) return T.status();
    m.T_vehicle_sensor = *T;
    m.azimuth_fov_rad = r.azimuth_fov_rad();
    m.elevation_fov_rad = r.elevation_fov_rad();
    m.min_range_m = r.min_range_m();
    m.max_range_m = r.max_range_m();
    m.cycle_time_s = r.cycle_time_s();
    m.range_rms_m = r.range_rms_m();
    m.azimuth_rms_rad = r.azimuth_rms_rad();
    m.range_rate_rms_mps = r.range_rate_rms_mps();
    v.rig.radars.push_back(std::move(m));
  }
  for (int i = 0; i < p.rig().point_clouds_size(); ++i) {
    const auto& c = p.rig().point_clouds(i);
    PointCloudMount m;
    m.sensor_id = c.sensor_id();
    auto T = PoseFromProto("vehicle.rig.point_clouds[" + std::to_string(i) + "].T_vehicle_sensor", c.t_vehicle_sensor());
    if (!T.ok()) return T.status();
    m.T_vehicle_sensor = *T;
    m.max_range_m = c.max_range_m();
    if (c.has_synthetic_scan()) {
      const auto& q = c.synthetic_scan();
      SyntheticScanOptions o;
      o.window_scans = q.window_scans();
      o.insert_distance_m = q.insert_distance_m();
      o.normal_radius_m = q.normal_radius_m();
      o.max_abs_normal_z = q.max_abs_normal_z();
      o.min_height_m = q.min_height_m();
      o.max_height_m = q.max_height_m();
      o.max_range_m = q.max_range_m();
      o.angle_bins = q.angle_bins();
      o.range_sigma_m = q.range_sigma_m();
      m.synthetic_scan = o;
    }
    v.rig.point_clouds.push_back(std::move(m));
  }
  const auto& g = p.rig().gnss_antenna_vehicle_m();
  v.rig.gnss_antenna_vehicle_m = Eigen::Vector3d(g.x(), g.y(), g.z());
  return v;
}

v1::Vehicle ToProto(const VehicleDescription& v) {
  v1::Vehicle p;
  p.set_vehicle_id(v.vehicle_id);
  p.set_fleet_id(v.fleet_id);
  p.set_map_id(v.map_id);
  p.set_mode(ModeToProto(v.mode));
  for (const auto& m : v.rig.radars) {
    auto* r = p.mutable_rig()->add_radars();
    r->set_sensor_id(m.sensor_id);
    r->set_model(ModelToProto(m.model));
    *r->mutable_t_vehicle_sensor() = PoseToProto(m.T_vehicle_sensor);
    r->set_azimuth_fov_rad(m.azimuth_fov_rad);
    r->set_elevation_fov_rad(m.elevation_fov_rad);
    r->set_min_range_m(m.min_range_m);
    r->set_max_range_m(m.max_range_m);
    r->set_cycle_time_s(m.cycle_time_s);
    r->set_range_rms_m(m.range_rms_m);
    r->set_azimuth_rms_rad(m.azimuth_rms_rad);
    r->set_range_rate_rms_mps(m.range_rate_rms_mps);
  }
  for (const auto& m : v.rig.point_clouds) {
    auto* c = p.mutable_rig()->add_point_clouds();
    c->set_sensor_id(m.sensor_id);
    *c->mutable_t_vehicle_sensor() = PoseToProto(m.T_vehicle_sensor);
    c->set_max_range_m(m.max_range_m);
    if (m.synthetic_scan) {
      const SyntheticScanOptions& o = *m.synthetic_scan;
      auto* q = c->mutable_synthetic_scan();
      q->set_window_scans(o.window_scans);
      q->set_insert_distance_m(o.insert_distance_m);
      q->set_normal_radius_m(o.normal_radius_m);
      q->set_max_abs_normal_z(o.max_abs_normal_z);
      q->set_min_height_m(o.min_height_m);
      q->set_max_height_m(o.max_height_m);
      q->set_max_range_m(o.max_range_m);
      q->set_angle_bins(o.angle_bins);
      q->set_range_sigma_m(o.range_sigma_m);
    }
  }
  auto* g = p.mutable_rig()->mutable_gnss_antenna_vehicle_m();
  g->set_x(v.rig.gnss_antenna_vehicle_m.x());
  g->set_y(v.rig.gnss_antenna_vehicle_m.y());
  g->set_z(v.rig.gnss_antenna_vehicle_m.z());
  return p;
}

StatusOr<SensorMessage> FromProto(const v1::SensorMessage& p) {
  SensorMessage m;
  m.seq = p.seq();
  m.stamp_ns = p.stamp_ns();
  switch (p.payload_case()) {
    case v1::SensorMessage::kRadarScan: {
      RadarScan scan;
      scan.sensor_id = p.radar_scan().sensor_id();
      scan.detections.reserve(static_cast<std::size_t>(p.radar_scan().detections_size()));
      for (const auto& d : p.radar_scan().detections()) {
        RadarDetection det;
        det.range_m = d.range_m();
        det.azimuth_rad = d.azimuth_rad();
        if (d.has_elevation_rad()) det.elevation_rad = d.elevation_rad();
        if (d.has_range_rate_mps()) det.range_rate_mps = d.range_rate_mps();
        det.rcs_dbsm = d.rcs_dbsm();
        det.range_rms_m = d.range_rms_m();
        det.azimuth_rms_rad = d.azimuth_rms_rad();
        det.range_rate_rms_mps = d.range_rate_rms_mps();
        if (d.has_ars408()) det.ars408 = ArsFromProto(d.ars408());
        scan.detections.push_back(det);
      }
      m.payload = std::move(scan);
      break;
    }
    case v1::SensorMessage::kWheelSpeed:
      m.payload = WheelSpeed{p.wheel_speed().speed_mps()};
      break;
    case v1::SensorMessage::kImu: {
      Imu imu;
      const auto& w = p.imu().angular_velocity_radps();
      const auto& a = p.imu().linear_acceleration_mps2();
      imu.angular_velocity_radps = Eigen::Vector3d(w.x(), w.y(), w.z());
      imu.linear_acceleration_mps2 = Eigen::Vector3d(a.x(), a.y(), a.z());
      m.payload = imu;
      break;
    }
    case v1::SensorMessage::kGnss: {
      const auto& g = p.gnss();
      if (!g.has_position()) return InvalidArgument("gnss.position: not set");
      GnssFix fix;
      fix.latitude_deg = g.position().latitude_deg();
      fix.longitude_deg = g.position().longitude_deg();
      fix.altitude_m = g.position().altitude_m();
      fix.horizontal_accuracy_m = g.horizontal_accuracy_m();
      fix.vertical_accuracy_m = g.vertical_accuracy_m();
      fix.fix_type = FixFromProto(g.fix_type());
      m.payload = fix;
      break;
    }
    case v1::SensorMessage::kPointCloud: {
      const auto& c = p.point_cloud();
      if (c.xyz_m_size() % 3 != 0) {
        return InvalidArgument("point_cloud.xyz_m: " + std::to_string(c.xyz_m_size()) + " values, not a multiple of 3");
      }
      PointCloud cloud;
      cloud.sensor_id = c.sensor_id();
      cloud.points_m.reserve(static_cast<std::size_t>(c.xyz_m_size() / 3));
      for (int i = 0; i + 2 < c.xyz_m_size(); i += 3) cloud.points_m.emplace_back(c.xyz_m(i), c.xyz_m(i + 1), c.xyz_m(i + 2));
      cloud.intensity.assign(c.intensity().begin(), c.intensity().end());
      m.payload = std::move(cloud);
      break;
    }
    case v1::SensorMessage::PAYLOAD_NOT_SET:
      return InvalidArgument("seq " + std::to_string(p.seq()) + ": payload: none of radar_scan, wheel_speed, imu, gnss, "
                             "point_cloud is set");
  }
  return m;
}

v1::SensorMessage ToProto(const SensorMessage& m) {
  v1::SensorMessage p;
  p.set_seq(m.seq);
  p.set_stamp_ns(m.stamp_ns);
  struct Visitor {
    v1::SensorMessage* p;
    void operator()(const RadarScan& s) const {
      auto* scan = p->mutable_radar_scan();
      scan->set_sensor_id(s.sensor_id);
      for (const auto& d : s.detections) {
        auto* o = scan->add_detections();
        o->set_range_m(d.range_m);
        o->set_azimuth_rad(d.azimuth_rad);
        if (d.elevation_rad) o->set_elevation_rad(*d.elevation_rad);
        if (d.range_rate_mps) o->set_range_rate_mps(*d.range_rate_mps);
        o->set_rcs_dbsm(d.rcs_dbsm);
        o->set_range_rms_m(d.range_rms_m);
        o->set_azimuth_rms_rad(d.azimuth_rms_rad);
        o->set_range_rate_rms_mps(d.range_rate_rms_mps);
        if (d.ars408) ArsToProto(*d.ars408, o->mutable_ars408());
      }
    }
    void operator()(const WheelSpeed& w) const { p->mutable_wheel_speed()->set_speed_mps(w.speed_mps); }
    void operator()(const Imu& i) const {
      auto* w = p->mutable_imu()->mutable_angular_velocity_radps();
      w->set_x(i.angular_velocity_radps.x());
      w->set_y(i.angular_velocity_radps.y());
      w->set_z(i.angular_velocity_radps.z());
      auto* a = p->mutable_imu()->mutable_linear_acceleration_mps2();
      a->set_x(i.linear_acceleration_mps2.x());
      a->set_y(i.linear_acceleration_mps2.y());
      a->set_z(i.linear_acceleration_mps2.z());
    }
    void operator()(const GnssFix& g) const {
      auto* o = p->mutable_gnss();
      o->mutable_position()->set_latitude_deg(g.latitude_deg);
      o->mutable_position()->set_longitude_deg(g.longitude_deg);
      o->mutable_position()->set_altitude_m(g.altitude_m);
      o->set_horizontal_accuracy_m(g.horizontal_accuracy_m);
      o->set_vertical_accuracy_m(g.vertical_accuracy_m);
      o->set_fix_type(FixToProto(g.fix_type));
    }
    void operator()(const PointCloud& c) const {
      auto* o = p->mutable_point_cloud();
      o->set_sensor_id(c.sensor_id);
      for (const auto& pt : c.points_m) {
        o->add_xyz_m(pt.x());
        o->add_xyz_m(pt.y());
        o->add_xyz_m(pt.z());
      }
      for (float v : c.intensity) o->add_intensity(v);
    }
  };
  std::visit(Visitor{&p}, m.payload);
  return p;
}

GeodeticOrigin FromProto(const v1::GeodeticPoint& p) { return {p.latitude_deg(), p.longitude_deg(), p.altitude_m()}; }

StatusOr<VehicleRegistration> FromProto(const v1::RegisterVehicleRequest& request) {
  if (!request.has_vehicle()) return InvalidArgument("vehicle: not set");
  VehicleRegistration registration;
  FLEETSLAM_ASSIGN_OR_RETURN(registration.vehicle, FromProto(request.vehicle()));
  if (request.has_map_origin()) {
    const auto& o = request.map_origin();
    if (!(std::abs(o.latitude_deg()) <= 90.0) || !(std::abs(o.longitude_deg()) <= 180.0) ||
        !std::isfinite(o.altitude_m())) {
      return InvalidArgument("map_origin: latitude_deg must be in [-90, 90], longitude_deg in [-180, 180], "
                             "altitude_m finite");
    }
    registration.map_origin = FromProto(o);
  }
  return registration;
}

v1::GeodeticPoint ToProto(const GeodeticOrigin& o) {
  v1::GeodeticPoint p;
  p.set_latitude_deg(o.latitude_deg);
  p.set_longitude_deg(o.longitude_deg);
  p.set_altitude_m(o.altitude_m);
  return p;
}

v1::Pose2D ToProto(const Rigid2d& pose) {
  v1::Pose2D p;
  p.set_x_m(pose.x_m());
  p.set_y_m(pose.y_m());
  p.set_yaw_rad(pose.yaw_rad());
  return p;
}

Rigid2d FromProto(const v1::Pose2D& p) { return Rigid2d({p.x_m(), p.y_m()}, p.yaw_rad()); }

WorldRegion FromProto(const v1::Region2D& r) { return {r.min_x_m(), r.min_y_m(), r.max_x_m(), r.max_y_m()}; }

v1::Region2D ToProto(const WorldRegion& r) {
  v1::Region2D p;
  p.set_min_x_m(r.min_x_m);
  p.set_min_y_m(r.min_y_m);
  p.set_max_x_m(r.max_x_m);
  p.set_max_y_m(r.max_y_m);
  return p;
}

v1::OccupancyGrid ToProto(const GridRaster& r, bool with_cells) {
  v1::OccupancyGrid g;
  g.set_resolution_m(r.resolution_m);
  g.set_origin_x_m(r.origin_x_m);
  g.set_origin_y_m(r.origin_y_m);
  g.set_width(r.width);
  g.set_height(r.height);
  if (with_cells) g.set_cells(std::string(r.cells.begin(), r.cells.end()));
  return g;
}

GridRaster FromProto(const v1::OccupancyGrid& g) {
  GridRaster r;
  r.resolution_m = g.resolution_m();
  r.origin_x_m = g.origin_x_m();
  r.origin_y_m = g.origin_y_m();
  r.width = g.width();
  r.height = g.height();
  r.cells.assign(g.cells().begin(), g.cells().end());
  return r;
}

v1::DynamicObject ToProto(const WorldObject& object) {
  v1::DynamicObject o;
  o.set_object_id(object.id);
  o.set_stamp_ns(object.stamp_ns);
  *o.mutable_t_world_object() = ToProto(object.T_world_object);
  o.set_length_m(object.length_m);
  o.set_width_m(object.width_m);
  o.set_velocity_x_mps(object.velocity_world_mps.x());
  o.set_velocity_y_mps(object.velocity_world_mps.y());
  o.set_detections(static_cast<uint32_t>(object.num_detections));
  return o;
}

v1::MergedObject ToProto(const MergedObject& object) {
  v1::MergedObject o;
  o.set_source_vehicle_id(object.source_vehicle_id);
  o.set_object_id(object.object_id);
  o.set_is_vehicle(object.is_vehicle);
  o.set_observed_stamp_ns(object.observed_stamp_ns);
  o.set_age_s(object.age_s);
  *o.mutable_t_ego_object() = ToProto(object.T_ego_object);
  o.set_velocity_x_mps(object.velocity_ego_mps.x());
  o.set_velocity_y_mps(object.velocity_ego_mps.y());
  o.set_length_m(object.length_m);
  o.set_width_m(object.width_m);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) o.add_covariance(object.covariance_ego(r, c));
  }
  for (const std::string& id : object.also_seen_by) o.add_also_seen_by(id);
  o.set_seen_by_ego(object.seen_by_ego);
  return o;
}

v1::WarningLevel ToProto(WarningLevel level) {
  switch (level) {
    case WarningLevel::kNone: return v1::WARNING_LEVEL_NONE;
    case WarningLevel::kCaution: return v1::WARNING_LEVEL_CAUTION;
    case WarningLevel::kWarning: return v1::WARNING_LEVEL_WARNING;
  }
  return v1::WARNING_LEVEL_UNSPECIFIED;
}

v1::WarningUpdate ToWarningUpdate(const WarningEvent& event) {
  v1::WarningUpdate u;
  u.set_ego_vehicle_id(event.ego_vehicle_id);
  u.set_map_id(event.map_id);
  u.set_stamp_ns(event.stamp_ns);
  WarningLevel level = WarningLevel::kNone;
  for (const CollisionWarning& w : event.cooperative.warnings) {
    if (w.level == WarningLevel::kNone) continue;
    level = std::max(level, w.level);
    v1::CollisionWarning* out = u.add_warnings();
    *out = ToProto(w);
    out->set_object_index(static_cast<uint32_t>(u.objects_size()));
    *u.add_objects() = ToProto(event.cooperative.objects.at(w.object_index));
  }
  u.set_level(ToProto(level));
  return u;
}

v1::CollisionWarning ToProto(const CollisionWarning& warning) {
  v1::CollisionWarning w;
  w.set_object_id(warning.object_id);
  w.set_seen_by_vehicle_id(warning.source_vehicle_id);
  if (warning.time_to_collision_s) w.set_time_to_collision_s(*warning.time_to_collision_s);
  w.set_distance_m(warning.gap_m);
  w.set_occluded_from_ego(warning.occluded_from_ego);
  w.set_level(ToProto(warning.level));
  w.set_safe_gap_m(warning.safe_gap_m);
  w.set_closing_speed_mps(warning.closing_speed_mps);
  w.set_object_index(static_cast<uint32_t>(warning.object_index));
  return w;
}

v1::LeftOutVehicle ToProto(const LeftOutVehicle& vehicle) {
  v1::LeftOutVehicle v;
  v.set_vehicle_id(vehicle.vehicle_id);
  switch (vehicle.reason) {
    case LeftOutReason::kNotInMapFrame: v.set_reason(v1::LEFT_OUT_REASON_NOT_IN_MAP_FRAME); break;
    case LeftOutReason::kNoData: v.set_reason(v1::LEFT_OUT_REASON_NO_DATA); break;
    case LeftOutReason::kStale: v.set_reason(v1::LEFT_OUT_REASON_STALE); break;
    case LeftOutReason::kOutsideRadius: v.set_reason(v1::LEFT_OUT_REASON_OUTSIDE_RADIUS); break;
  }
  v.set_detail(vehicle.detail);
  return v;
}

v1::MergedVehicle ToProto(const MergedVehicle& vehicle) {
  v1::MergedVehicle v;
  v.set_vehicle_id(vehicle.vehicle_id);
  v.set_stamp_ns(vehicle.stamp_ns);
  v.set_age_s(vehicle.age_s);
  v.set_grid_fused(vehicle.grid_fused);
  v.set_objects(static_cast<uint32_t>(vehicle.objects));
  return v;
}

v1::GetMergedViewResponse ToProto(const MergedView& view) {
  v1::GetMergedViewResponse r;
  *r.mutable_grid() = ToProto(view.grid, /*with_cells=*/true);
  for (const CollisionWarning& w : view.warnings) *r.add_warnings() = ToProto(w);
  r.set_map_id(view.map_id);
  r.set_stamp_ns(view.stamp_ns);
  *r.mutable_t_world_ego() = ToProto(view.T_world_ego);
  r.set_ego_velocity_x_mps(view.ego_velocity_mps.x());
  r.set_ego_velocity_y_mps(view.ego_velocity_mps.y());
  r.set_radius_m(view.radius_m);
  for (const MergedObject& o : view.objects) *r.add_merged_objects() = ToProto(o);
  for (const MergedVehicle& v : view.vehicles) *r.add_vehicles() = ToProto(v);
  for (const LeftOutVehicle& l : view.left_out) *r.add_left_out() = ToProto(l);
  r.set_stale_objects(static_cast<uint32_t>(view.stale_objects));
  r.set_ego_yaw_rate_radps(view.ego_yaw_rate_radps);
  return r;
}

// The status counters are plain uint64 / double fields, so their size counts them: a counter added in core stops
// the build here until it has a field in service.proto and a line in its ToProto below.
static_assert(sizeof(SessionCounters) == 5 * 8, "SessionCounters changed: update VehicleStatus and ToProto");
static_assert(sizeof(TrajectoryBuilderCounters) == 16 * 8,
              "TrajectoryBuilderCounters changed: update RadarFrontendCounters and ToProto");
// (Its two duration histograms are not in the API: the metrics endpoint exports them, server/metrics.h.)
static_assert(sizeof(TrajectoryGraphCounters) == 21 * 8 + 2 * sizeof(DurationHistogram),
              "TrajectoryGraphCounters changed: update PoseGraphCounters and ToProto");
static_assert(sizeof(LocalSlamCounters) == 7 * 8, "LocalSlamCounters changed: update its message and ToProto");
static_assert(sizeof(RoadBoundaryCounters) == 5 * 8, "RoadBoundaryCounters changed: update its message and ToProto");
static_assert(sizeof(PointCloudMapCounters) == 4 * 8, "PointCloudMapCounters changed: update its message and ToProto");

v1::MergeStatus ToProto(const MergeStatusInfo& m) {
  v1::MergeStatus out;
  out.set_frame(m.frame);
  out.set_method(m.method);
  out.set_has_merged_at(m.merged_at_data_s.has_value());
  out.set_merged_at_data_s(m.merged_at_data_s.value_or(0.0));
  *out.mutable_t_map_frame() = ToProto(m.T_map_frame);
  if (m.method == "place_recognition") {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) out.add_covariance(m.covariance(r, c));
    }
  }
  out.set_attempts(m.attempts);
  out.set_candidates(m.candidates);
  out.set_mean_attempt_ms(m.attempts > 0 ? m.total_attempt_ms / static_cast<double>(m.attempts) : 0.0);
  out.set_max_attempt_ms(m.max_attempt_ms);
  out.set_last_rejection(m.last_rejection);
  out.set_matched_vehicle_id(m.matched_vehicle_id);
  out.set_search_score(m.search_score);
  out.set_icp_inlier_fraction(m.icp_inlier_fraction);
  *out.mutable_t_map_frame_search() = ToProto(m.T_map_frame_search);
  *out.mutable_t_map_frame_icp() = ToProto(m.T_map_frame_icp);
  out.set_agreeing_matches(static_cast<uint32_t>(m.agreeing_matches));
  return out;
}

v1::VehicleStatus ToProto(const VehicleStatusInfo& info) {
  v1::VehicleStatus v;
  *v.mutable_merge() = ToProto(info.merge);
  v.set_vehicle_id(info.vehicle.vehicle_id);
  v.set_map_id(info.vehicle.map_id);
  v.set_mode(ModeToProto(info.vehicle.mode));
  v.set_finished(info.finished);
  v.set_streaming(info.streaming);
  v.set_restored(info.restored);
  v.set_optimized(info.optimized);
  v.set_world_alignment(info.world_alignment);
  v.set_messages_accepted(info.counters.messages_accepted);
  v.set_messages_rejected(info.counters.messages_rejected);
  v.set_messages_processed(info.counters.messages_processed);
  v.set_last_accepted_seq(info.counters.last_accepted_seq);
  v.set_last_processed_seq(info.counters.last_processed_seq);
  v.set_scans_processed(info.scans_processed);
  v.set_detections_inserted(info.detections_inserted);
  v.set_queue_depth(static_cast<uint32_t>(info.queue_depth));
  v.set_distance_travelled_m(info.distance_travelled_m);
  *v.mutable_frontend() = ToProto(info.builder);
  *v.mutable_local_slam() = ToProto(info.local_slam);
  *v.mutable_boundaries() = ToProto(info.boundaries);
  *v.mutable_point_clouds() = ToProto(info.point_cloud_map);
  if (info.pose_graph) *v.mutable_pose_graph() = ToProto(*info.pose_graph);
  return v;
}

v1::MapStatus ToProto(const MapStatusInfo& info) {
  v1::MapStatus m;
  m.set_map_id(info.map_id);
  *m.mutable_geodetic_origin() = ToProto(info.origin);
  m.set_resolution_m(info.resolution_m);
  m.set_tiles(info.tiles);
  m.set_memory_bytes(info.memory_bytes);
  if (info.extent) *m.mutable_extent() = ToProto(*info.extent);
  m.set_rebuilds(info.rebuilds);
  m.set_last_rebuild_wall_s(info.last_rebuild_wall_s);
  m.set_octomap_nodes(info.octomap_nodes);
  m.set_octomap_memory_bytes(info.octomap_memory_bytes);
  return m;
}

v1::RadarFrontendCounters ToProto(const TrajectoryBuilderCounters& c) {
  v1::RadarFrontendCounters o;
  o.set_scans(c.scans);
  o.set_radar_cycles(c.cycles);
  o.set_cycles_with_ego_velocity(c.cycles_with_ego_velocity);
  o.set_detections_in(c.detections_in);
  o.set_detections_rejected(c.detections_rejected);
  o.set_detections_static(c.detections_static);
  o.set_detections_dynamic(c.detections_dynamic);
  o.set_detections_unclassified(c.detections_unclassified);
  o.set_detections_inserted(c.detections_inserted);
  o.set_wheel_speeds(c.wheel_speeds);
  o.set_imus(c.imus);
  o.set_gnss_fixes(c.gnss_fixes);
  o.set_point_clouds(c.point_clouds);
  o.set_ekf_refused(c.ekf_refused);
  o.set_ekf_gated(c.ekf_gated);
  o.set_detections_held_back(c.detections_held_back);
  return o;
}

v1::LocalSlamCounters ToProto(const LocalSlamCounters& c) {
  v1::LocalSlamCounters o;
  o.set_scans(c.scans);
  o.set_matched(c.matched);
  o.set_rejected(c.rejected);
  o.set_too_few_points(c.too_few_points);
  o.set_recovered(c.recovered);
  o.set_mean_match_probability(c.mean_match_probability);
  o.set_min_match_probability(c.min_match_probability);
  return o;
}

v1::PoseGraphCounters ToProto(const TrajectoryGraphCounters& c) {
  v1::PoseGraphCounters o;
  o.set_nodes(c.nodes);
  o.set_submaps(c.submaps);
  o.set_optimizations(c.optimizations);
  o.set_loop_searches(c.loop_searches);
  o.set_loop_candidates_matched(c.loop_candidates_matched);
  o.set_loop_closures_added(c.loop_closures_added);
  o.set_map_searches(c.map_searches);
  o.set_map_matches_added(c.map_matches_added);
  o.set_peer_submaps(c.peer_submaps);
  o.set_fleet_searches(c.fleet_searches);
  o.set_fleet_closures_added(c.fleet_closures_added);
  o.set_matchers_built(c.matchers_built);
  o.set_gnss_priors(c.gnss_priors);
  o.set_odometry_fallbacks(c.odometry_fallbacks);
  o.set_nodes_rejected(c.nodes_rejected);
  o.set_last_optimization_wall_s(c.last_optimization_wall_s);
  o.set_last_loop_search_wall_s(c.last_loop_search_wall_s);
  o.set_loop_closures_inconsistent(c.loop_closures_inconsistent);
  o.set_loop_closures_downweighted(c.loop_closures_downweighted);
  o.set_max_closure_correction_m(c.max_closure_correction_m);
  o.set_max_closure_correction_rad(c.max_closure_correction_rad);
  return o;
}

v1::PointCloudMapCounters ToProto(const PointCloudMapCounters& c) {
  v1::PointCloudMapCounters o;
  o.set_clouds_inserted(c.clouds_inserted);
  o.set_clouds_waiting_for_alignment(c.clouds_waiting_for_alignment);
  o.set_points_inserted(c.points_inserted);
  o.set_points_out_of_bounds(c.points_out_of_bounds);
  return o;
}

namespace {

// Polyline vertices as poses: yaw = direction of the segment starting at the vertex (the last: ending at it).
void AddPolyline(const std::vector<Eigen::Vector2d>& pts, v1::RoadBoundary* b) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    Eigen::Vector2d d = Eigen::Vector2d::Zero();
    if (i + 1 < pts.size()) d = pts[i + 1] - pts[i];
    if (d.squaredNorm() < 1e-18 && i > 0) d = pts[i] - pts[i - 1];
    auto* p = b->add_points();
    p->set_x_m(pts[i].x());
    p->set_y_m(pts[i].y());
    p->set_yaw_rad(d.squaredNorm() < 1e-18 ? 0.0 : std::atan2(d.y(), d.x()));
  }
}

void SetMass(const BoundaryMass& m, v1::RoadBoundary* b) {
  b->set_mass_boundary(m.boundary);
  b->set_mass_not_boundary(m.not_boundary);
  b->set_mass_unknown(m.unknown);
}

}  // namespace

v1::RoadBoundary ToProto(const BoundaryEstimate& e) {
  v1::RoadBoundary b;
  b.set_track_id(e.track_id);
  b.set_side(e.side == BoundarySideKind::kLeft ? v1::BOUNDARY_SIDE_LEFT : v1::BOUNDARY_SIDE_RIGHT);
  AddPolyline(e.points_world, &b);
  for (double c : e.segment_confidence) b.add_segment_confidence(c);
  b.set_lateral_distance_m(e.lateral_distance_m);
  SetMass(e.mass, &b);
  b.set_measured(e.measured);
  return b;
}

v1::RoadBoundary ToProto(const FusedBoundary& f) {
  v1::RoadBoundary b;
  b.set_track_id(f.id);
  b.set_side(v1::BOUNDARY_SIDE_UNSPECIFIED);
  AddPolyline(f.points_world, &b);
  const auto mean = [&](std::size_t i) {
    const uint32_t n = i < f.observations.size() ? f.observations[i] : 0;
    const double w = i < f.weight.size() ? f.weight[i] : 0.0;
    return n > 0 ? std::clamp(w / n, 0.0, 1.0) : 0.0;
  };
  for (std::size_t i = 0; i + 1 < f.points_world.size(); ++i) b.add_segment_confidence(std::min(mean(i), mean(i + 1)));
  for (uint32_t n : f.observations) b.add_vertex_observations(n);
  for (const auto& v : f.vehicles) b.add_vehicle_ids(v);  // std::set: sorted
  SetMass(f.mass, &b);
  return b;
}

v1::RoadBoundaryCounters ToProto(const RoadBoundaryCounters& c) {
  v1::RoadBoundaryCounters o;
  o.set_frames(c.frames);
  o.set_segments_accepted(c.segments_accepted);
  o.set_segments_predicted(c.segments_predicted);
  o.set_tracks_started(c.tracks_started);
  o.set_tracks_dropped(c.tracks_dropped);
  return o;
}

}  // namespace fleetslam
