#include "core/dataset/nuscenes_sweeps_reader.h"

#include <array>
#include <filesystem>

#include "core/common/math.h"
#include "core/dataset/nuscenes_pcd.h"
#include "core/dataset/nuscenes_reader.h"
#include "core/io/csv_table.h"

namespace fleetslam {
namespace {

namespace fs = std::filesystem;

struct RadarName {
  const char* directory;
  const char* channel;
};
constexpr std::array<RadarName, 5> kRadars = {{{"front", "RADAR_FRONT"},
                                               {"left", "RADAR_FRONT_LEFT"},
                                               {"right", "RADAR_FRONT_RIGHT"},
                                               {"rear_left", "RADAR_BACK_LEFT"},
                                               {"rear_right", "RADAR_BACK_RIGHT"}}};

StatusOr<RadarMount> ReadMount(const fs::path& file, const char* channel) {
  StatusOr<CsvTable> t = CsvTable::Read(file.string());
  if (!t.ok()) return t.status();
  StatusOr<std::vector<size_t>> c = t->Columns({"Tx", "Ty", "Tz", "q1", "q2", "q3", "q4"});
  if (!c.ok()) return c.status();
  if (t->rows() != 1) return InvalidArgument(file.string() + ": " + std::to_string(t->rows()) + " rows, expected 1");
  const auto v = [&](size_t k) { return t->at(0, (*c)[k]); };
  const Eigen::Quaterniond q(v(3), v(4), v(5), v(6));
  if (q.norm() < 0.5) return InvalidArgument(file.string() + ": the quaternion q1..q4 is not a rotation");
  return NuScenesRadarMount(channel, Eigen::Vector3d(v(0), v(1), v(2)), q);
}

StatusOr<RadarScan> ReadSweep(const fs::path& file, const char* channel) {
  StatusOr<CsvTable> t = CsvTable::Read(file.string());
  if (!t.ok()) return t.status();
  StatusOr<std::vector<size_t>> c = t->Columns({"x", "y", "vx", "vy", "vx_comp", "vy_comp", "x_rms", "y_rms", "vx_rms",
                                                "vy_rms", "rcs", "pdh0", "dyn_prop", "ambig_state", "valid_state"});
  if (!c.ok()) return c.status();
  RadarScan scan;
  scan.sensor_id = channel;
  scan.detections.reserve(t->rows());
  for (size_t r = 0; r < t->rows(); ++r) {
    const auto v = [&](size_t k) { return t->at(r, (*c)[k]); };
    const auto code = [&](size_t k) { return static_cast<uint32_t>(std::max(0.0, v(k))); };
    Ars408Cluster cluster;
    cluster.cluster_id = static_cast<uint32_t>(r);
    cluster.vx_mps = v(2);
    cluster.vy_mps = v(3);
    cluster.vx_comp_mps = v(4);
    cluster.vy_comp_mps = v(5);
    cluster.x_rms_m = v(6);
    cluster.y_rms_m = v(7);
    cluster.vx_rms_mps = v(8);
    cluster.vy_rms_mps = v(9);
    cluster.pdh0 = code(11);
    cluster.dyn_prop = code(12);
    cluster.ambig_state = code(13);
    cluster.invalid_state = code(14);
    scan.detections.push_back(Ars408Detection(v(0), v(1), 0.0, v(10), cluster));
  }
  return scan;
}

Status ReadRadar(const fs::path& radar_dir, const RadarName& name, RecordedDrive* drive) {
  StatusOr<RadarMount> mount =
      ReadMount(radar_dir / (std::string(name.directory) + "_calib_extrinsic.csv"), name.channel);
  if (!mount.ok()) return mount.status();
  drive->rig.radars.push_back(*mount);
  const fs::path dir = radar_dir / name.directory;
  StatusOr<CsvTable> stamps = CsvTable::Read((dir / "time_stamps_sec.csv").string());
  if (!stamps.ok()) return stamps.status();
  StatusOr<size_t> column = stamps->Column("timestamp_sec");
  if (!column.ok()) return column.status();
  for (size_t n = 1; n <= stamps->rows(); ++n) {
    const fs::path file = dir / (std::to_string(n) + ".csv");
    if (!fs::exists(file)) {
      return NotFound(file.string() + ": missing (" + (dir / "time_stamps_sec.csv").string() + " has " +
                      std::to_string(stamps->rows()) + " sweeps)");
    }
    StatusOr<RadarScan> scan = ReadSweep(file, name.channel);
    if (!scan.ok()) return scan.status();
    drive->messages.push_back({RelativeSecondsToStampNs(stamps->at(n - 1, *column)), std::move(*scan), {}});
  }
  if (fs::exists(dir / (std::to_string(stamps->rows() + 1) + ".csv"))) {
    return InvalidArgument(dir.string() + ": more sweep files than the " + std::to_string(stamps->rows()) +
                           " stamps of time_stamps_sec.csv");
  }
  return Status::Ok();
}

Status ReadWheelSpeeds(const fs::path& file, RecordedDrive* drive) {
  StatusOr<CsvTable> t = CsvTable::Read(file.string());
  if (!t.ok()) return t.status();
  StatusOr<std::vector<size_t>> c = t->Columns({"timestamp_sec", "RR_wheel_speed", "RL_wheel_speed"});
  if (!c.ok()) return c.status();
  constexpr double kMpsPerRpm = 2.0 * kPi * kNuScenesWheelRadiusM / 60.0;
  for (size_t r = 0; r < t->rows(); ++r) {
    const double rpm = 0.5 * (t->at(r, (*c)[1]) + t->at(r, (*c)[2]));
    drive->messages.push_back({RelativeSecondsToStampNs(t->at(r, (*c)[0])), WheelSpeed{rpm * kMpsPerRpm}, {}});
  }
  return Status::Ok();
}

Status ReadImu(const fs::path& file, RecordedDrive* drive) {
  StatusOr<CsvTable> t = CsvTable::Read(file.string());
  if (!t.ok()) return t.status();
  StatusOr<std::vector<size_t>> c =
      t->Columns({"timestamp_sec", "ax", "ay", "az", "rot_rate_x", "rot_rate_y", "rot_rate_z"});
  if (!c.ok()) return c.status();
  for (size_t r = 0; r < t->rows(); ++r) {
    const auto v = [&](size_t k) { return t->at(r, (*c)[k]); };
    Imu imu;
    imu.linear_acceleration_mps2 = Eigen::Vector3d(v(1), v(2), v(3));
    imu.angular_velocity_radps = Eigen::Vector3d(v(4), v(5), v(6));
    drive->messages.push_back({RelativeSecondsToStampNs(v(0)), imu, {}});
  }
  return Status::Ok();
}

Status ReadReference(const fs::path& file, RecordedDrive* drive) {
  StatusOr<CsvTable> t = CsvTable::Read(file.string());
  if (!t.ok()) return t.status();
  StatusOr<std::vector<size_t>> c = t->Columns({"timestamp_sec", "px", "py", "pz", "q1", "q2", "q3", "q4"});
  if (!c.ok()) return c.status();
  for (size_t r = 0; r < t->rows(); ++r) {
    const auto v = [&](size_t k) { return t->at(r, (*c)[k]); };
    ReferencePose p;
    p.stamp_ns = RelativeSecondsToStampNs(v(0));
    if (!drive->reference.empty() && p.stamp_ns <= drive->reference.back().stamp_ns) {
      return InvalidArgument(file.string() + ": row " + std::to_string(r + 1) + ": stamps not increasing");
    }
    p.T_world_vehicle.linear() = Eigen::Quaterniond(v(4), v(5), v(6), v(7)).normalized().toRotationMatrix();
    p.T_world_vehicle.translation() = Eigen::Vector3d(v(1), v(2), v(3));
    drive->reference.push_back(p);
  }
  if (drive->reference.size() < 2) return InvalidArgument(file.string() + ": fewer than 2 reference poses");
  return Status::Ok();
}

}  // namespace

StatusOr<RecordedDrive> ReadNuScenesSweeps(const std::string& scene_dir) {
  const fs::path dir(scene_dir);
  if (!fs::is_directory(dir / "radar") || !fs::is_directory(dir / "can")) {
    return NotFound(scene_dir + ": not a nuScenes sweeps scene (expected radar/ and can/ in it)");
  }
  RecordedDrive drive;
  drive.dataset = "nuscenes-sweeps";
  drive.scene = fs::absolute(dir).lexically_normal().filename().string();
  if (drive.scene.empty()) drive.scene = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  for (const RadarName& name : kRadars) FLEETSLAM_RETURN_IF_ERROR(ReadRadar(dir / "radar", name, &drive));
  FLEETSLAM_RETURN_IF_ERROR(ReadWheelSpeeds(dir / "can" / "zoe_veh_signal.csv", &drive));
  FLEETSLAM_RETURN_IF_ERROR(ReadImu(dir / "can" / "imu_signal.csv", &drive));
  FLEETSLAM_RETURN_IF_ERROR(ReadReference(dir / "can" / "gt_pose.csv", &drive));
  SortByStamp(&drive.messages);
  drive.description = "nuScenes " + drive.scene + ", every sweep of 5 ARS 408-21 radars, rear wheel speeds and IMU " +
                      "from the CAN bus; the localisation pose (can/gt_pose.csv) as ground truth, evaluation only";
  return drive;
}

}  // namespace fleetslam
