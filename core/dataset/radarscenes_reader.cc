#include "core/dataset/radarscenes_reader.h"

#include <filesystem>
#include <map>

#include "core/common/math.h"
#include "core/common/time.h"
#include "core/io/csv_table.h"

namespace fleetslam {
namespace {

namespace fs = std::filesystem;

// The car's odometry at one stamp, and the reference pose the extract pairs with it.
struct OdometrySample {
  double vx_mps = 0.0;
  double yaw_rate_radps = 0.0;
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

RadarMount RadarScenesRadarMount(int k) {
  const RadarScenesMount& m = kRadarScenesMounts[static_cast<size_t>(k - 1)];
  RadarMount mount;
  mount.sensor_id = "radar" + std::to_string(k);
  mount.model = RadarModel::kGenericRadar;
  mount.T_vehicle_sensor = Eigen::Isometry3d::Identity();
  mount.T_vehicle_sensor.linear() = Eigen::AngleAxisd(m.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  mount.T_vehicle_sensor.translation() = Eigen::Vector3d(m.x_m, m.y_m, 0.0);
  // What the sequence's scans hold: azimuth within +-70 deg (1.2217 rad), range 1-100 m.
  mount.azimuth_fov_rad = DegToRad(141.0);
  mount.min_range_m = 0.5;
  mount.max_range_m = 105.0;
  mount.cycle_time_s = 0.075;  // about 13 Hz per radar
  mount.range_rms_m = 0.15;
  mount.azimuth_rms_rad = DegToRad(0.5);
  mount.range_rate_rms_mps = 0.1;
  return mount;
}

StatusOr<RecordedMessage> ReadScan(const fs::path& file, const std::string& sensor_id) {
  StatusOr<CsvTable> t = CsvTable::Read(file.string());
  if (!t.ok()) return t.status();
  StatusOr<std::vector<size_t>> c = t->Columns({"range", "azimuth", "vr", "rcs", "label_id"});
  if (!c.ok()) return c.status();
  RadarScan scan;
  scan.sensor_id = sensor_id;
  RecordedMessage message;
  for (size_t r = 0; r < t->rows(); ++r) {
    const auto v = [&](size_t k) { return t->at(r, (*c)[k]); };
    RadarDetection d;
    d.range_m = v(0);
    d.azimuth_rad = v(1);
    d.range_rate_mps = v(2);
    d.rcs_dbsm = v(3);
    scan.detections.push_back(d);
    message.detection_labels.push_back(static_cast<int32_t>(v(4)));
  }
  message.payload = std::move(scan);
  return message;
}

Status ReadRadar(const fs::path& dir, int k, RecordedDrive* drive, std::map<int64_t, OdometrySample>* odometry) {
  const RadarMount mount = RadarScenesRadarMount(k);
  drive->rig.radars.push_back(mount);
  const fs::path index = dir / "timestamp_and_odom.csv";
  StatusOr<CsvTable> t = CsvTable::Read(index.string());
  if (!t.ok()) return t.status();
  StatusOr<std::vector<size_t>> c =
      t->Columns({"timestamp_rad", "timestamp_odom", "x_loc", "y_loc", "yaw_loc", "vx_ego", "yaw_rate_ego"});
  if (!c.ok()) return c.status();
  for (size_t n = 1; n <= t->rows(); ++n) {
    const auto v = [&](size_t col) { return t->at(n - 1, (*c)[col]); };
    const fs::path file = dir / (std::to_string(n) + ".csv");
    if (!fs::exists(file)) {
      return NotFound(file.string() + ": missing (" + index.string() + " has " + std::to_string(t->rows()) + " scans)");
    }
    StatusOr<RecordedMessage> message = ReadScan(file, mount.sensor_id);
    if (!message.ok()) return message.status();
    message->stamp_ns = RelativeSecondsToStampNs(v(0));
    drive->messages.push_back(std::move(*message));
    const OdometrySample sample{v(5), v(6), v(2), v(3), v(4)};
    const auto [it, inserted] = odometry->emplace(RelativeSecondsToStampNs(v(1)), sample);
    if (!inserted && (it->second.vx_mps != sample.vx_mps || it->second.x_m != sample.x_m)) {
      return InvalidArgument(index.string() + ": row " + std::to_string(n) +
                             ": timestamp_odom repeats an earlier stamp with different odometry or pose");
    }
  }
  if (fs::exists(dir / (std::to_string(t->rows() + 1) + ".csv"))) {
    return InvalidArgument(dir.string() + ": more scan files than the " + std::to_string(t->rows()) + " rows of " +
                           index.string());
  }
  return Status::Ok();
}

void AddOdometry(const std::map<int64_t, OdometrySample>& odometry, RecordedDrive* drive) {
  const std::vector<std::pair<int64_t, OdometrySample>> samples(odometry.begin(), odometry.end());
  constexpr size_t kHalfWindow = 5;
  for (size_t i = 0; i < samples.size(); ++i) {
    const auto& [stamp_ns, s] = samples[i];
    const size_t a = i >= kHalfWindow ? i - kHalfWindow : 0;
    const size_t b = std::min(samples.size() - 1, i + kHalfWindow);
    const double dt_s = NanosToSeconds(samples[b].first - samples[a].first);
    const double dvdt = dt_s > 0.0 ? (samples[b].second.vx_mps - samples[a].second.vx_mps) / dt_s : 0.0;
    Imu imu;
    imu.angular_velocity_radps = Eigen::Vector3d(0.0, 0.0, s.yaw_rate_radps);
    imu.linear_acceleration_mps2 = Eigen::Vector3d(dvdt, s.vx_mps * s.yaw_rate_radps, 0.0);
    drive->messages.push_back({stamp_ns, WheelSpeed{s.vx_mps}, {}});
    drive->messages.push_back({stamp_ns, imu, {}});
    ReferencePose p;
    p.stamp_ns = stamp_ns;
    p.T_world_vehicle.linear() = Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    p.T_world_vehicle.translation() = Eigen::Vector3d(s.x_m, s.y_m, 0.0);
    drive->reference.push_back(p);
  }
}

}  // namespace

StatusOr<RecordedDrive> ReadRadarScenes(const std::string& sequence_dir) {
  const fs::path dir(sequence_dir);
  if (!fs::is_directory(dir / "radar1")) {
    return NotFound(sequence_dir + ": not a RadarScenes sequence (expected radar1/ .. radar4/ in it)");
  }
  RecordedDrive drive;
  drive.dataset = "radarscenes";
  const fs::path normal = fs::absolute(dir).lexically_normal();
  drive.scene = normal.has_filename() ? normal.filename().string() : normal.parent_path().filename().string();
  drive.label_scheme =
      "radarscenes label_id: 0-10 moving road users (car, large vehicle, truck, bus, train, "
      "bicycle, motorized two-wheeler, pedestrian, pedestrian group, animal, other), 11 static";
  drive.static_label = kRadarScenesStaticLabel;
  std::map<int64_t, OdometrySample> odometry;
  for (int k = 1; k <= 4; ++k) {
    FLEETSLAM_RETURN_IF_ERROR(ReadRadar(dir / ("radar" + std::to_string(k)), k, &drive, &odometry));
  }
  if (odometry.size() < 2) return InvalidArgument(sequence_dir + ": fewer than 2 odometry stamps");
  AddOdometry(odometry, &drive);
  SortByStamp(&drive.messages);
  drive.description = "RadarScenes sequence " + drive.scene + ", 4 77 GHz corner radars, the car's speed and yaw " +
                      "rate; the reference pose and per-detection labels as ground truth, evaluation only";
  return drive;
}

}  // namespace fleetslam
