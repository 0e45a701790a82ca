// `fleetslam dataset <format>`: converters from public datasets to the fleetslam log format. Ground truth
// goes into the log's evaluation-only header field (never sent to a server) and, optionally, a TUM file.
#include <algorithm>
#include <cstdio>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/dataset/carmen_log.h"
#include "client/dataset/carmen_truth.h"
#include "client/dataset/nuscenes_log.h"
#include "client/dataset/recorded_drive_log.h"
#include "client/log_file.h"
#include "client/progress.h"
#include "core/common/time.h"
#include "core/io/map_image.h"
#include "core/dataset/carmen_reader.h"
#include "core/dataset/nuscenes_reader.h"
#include "core/dataset/nuscenes_sweeps_reader.h"
#include "core/dataset/radarscenes_reader.h"

namespace fleetslam::cli {
namespace {

// The progress line of a conversion (client/progress.h): reading the dataset (its time only: the readers are
// one call), then writing the records (WriteConvertedLog).
std::unique_ptr<ProgressLine> ReadingProgress(const Global& g, const char* what, const std::string& source) {
  auto progress = std::make_unique<ProgressLine>(what, "records", ProgressLine::TerminalWanted(g.json));
  progress->SetPhase("reading " + source);
  progress->Follow();
  return progress;
}

// Warns about the records a server would reject, then writes the log (header stamped with the converter).
Status WriteConvertedLog(const char* what, const std::vector<std::string>& invalid_record_messages,
                         v1::LogHeader* header, const std::vector<v1::LogRecord>& records, const std::string& out,
                         ProgressLine* progress) {
  progress->SetPhase("writing " + out);
  header->set_created_by(std::string("fleetslam ") + what + " " + FLEETSLAM_VERSION);
  StatusOr<std::unique_ptr<LogWriter>> writer = LogWriter::Create(out, *header);
  FLEETSLAM_RETURN_IF_ERROR(writer.status());
  int64_t first_ns = records.empty() ? 0 : records.front().message().stamp_ns(), last_ns = first_ns;
  for (const v1::LogRecord& record : records) {
    first_ns = std::min(first_ns, record.message().stamp_ns());
    last_ns = std::max(last_ns, record.message().stamp_ns());
  }
  uint64_t written = 0;
  for (const v1::LogRecord& record : records) {
    FLEETSLAM_RETURN_IF_ERROR((*writer)->Append(record));
    progress->Update({++written, records.size(), static_cast<double>(record.message().stamp_ns() - first_ns) * 1e-9,
                      static_cast<double>(last_ns - first_ns) * 1e-9});
  }
  FLEETSLAM_RETURN_IF_ERROR((*writer)->Close());
  progress->Finish();  // before the warnings and the summary
  for (const std::string& m : invalid_record_messages) {
    std::fprintf(stderr, "fleetslam: %s: warning: a server would reject %s\n", what, m.c_str());
  }
  return Status::Ok();
}

// A whole drive, read by `read`, as a log and (with --reference) a TUM file.
int DatasetRecordedDrive(const Global& g, const DatasetOptions& o, const char* what,
                         StatusOr<RecordedDrive> (*read)(const std::string&)) {
  const auto progress = ReadingProgress(g, what, o.dir);
  StatusOr<RecordedDrive> drive = read(o.dir);
  if (!drive.ok()) return Fail(what, drive.status());
  if (o.radar_only) {
    auto& m = drive->messages;
    m.erase(std::remove_if(m.begin(), m.end(),
                           [](const RecordedMessage& r) { return !std::holds_alternative<RadarScan>(r.payload); }),
            m.end());
  }
  StatusOr<RecordedDriveLog> log = RecordedDriveToLog(*drive);
  if (!log.ok()) return Fail(what, log.status());
  if (const Status s = WriteConvertedLog(what, log->invalid_record_messages, &log->header, log->records, o.out,
                                         progress.get());
      !s.ok()) {
    return Fail(what, s);
  }
  if (!o.reference.empty()) {
    if (const Status s = WriteFile(o.reference, FormatReferenceTum(drive->reference)); !s.ok()) return Fail(what, s);
  }
  const double duration_s = NanosToSeconds(drive->messages.back().stamp_ns - drive->messages.front().stamp_ns);
  double length_m = 0.0;
  for (size_t i = 1; i < drive->reference.size(); ++i) {
    length_m += (drive->reference[i].T_world_vehicle.translation() - drive->reference[i - 1].T_world_vehicle.translation())
                    .head<2>()
                    .norm();
  }
  const std::string& vehicle_id = log->header.vehicles(0).vehicle_id();
  if (g.json) {
    nlohmann::json j = {{"log", o.out}, {"reference", o.reference}, {"dataset", drive->dataset},
                        {"scene", drive->scene}, {"vehicle_id", vehicle_id}, {"radars", drive->rig.radars.size()},
                        {"scans", log->radar_scans}, {"detections", log->detections},
                        {"wheel_speeds", log->wheel_speeds}, {"imu", log->imus}, {"duration_s", duration_s},
                        {"reference_poses", drive->reference.size()}, {"reference_length_m", length_m},
                        {"records", log->records.size()}, {"records_failing_validation", log->invalid_records}};
    if (!drive->label_scheme.empty()) j["labelled_moving_detections"] = log->labelled_moving;
    PrintJson(j);
  } else {
    std::printf("wrote %zu scans of %zu radars (%zu detections%s), %zu wheel speeds and %zu IMU samples (%.1f s) of "
                "vehicle %s to %s; ground truth: %zu reference poses over %.0f m%s%s\n",
                log->radar_scans, drive->rig.radars.size(), log->detections,
                drive->label_scheme.empty() ? ""
                                            : (", " + std::to_string(log->labelled_moving) + " labelled moving").c_str(),
                log->wheel_speeds, log->imus, duration_s, vehicle_id.c_str(), o.out.c_str(), drive->reference.size(),
                length_m, o.reference.empty() ? "" : "; reference trajectory in ", o.reference.c_str());
  }
  return log->invalid_records > 0 ? 3 : 0;
}

}  // namespace

int DatasetNuScenesSweeps(const Global& g, const DatasetOptions& o) {
  return DatasetRecordedDrive(g, o, "dataset nuscenes-sweeps", &ReadNuScenesSweeps);
}

int DatasetRadarScenes(const Global& g, const DatasetOptions& o) {
  return DatasetRecordedDrive(g, o, "dataset radarscenes", &ReadRadarScenes);
}

int DatasetNuScenes(const Global& g, const DatasetOptions& o) {
  const char* what = "dataset nuscenes";
  if (o.out.empty()) return Fail(what, InvalidArgument("-o/--out LOG is required")) + 1;
  const auto progress = ReadingProgress(g, what, o.dir);
  StatusOr<NuScenesScene> scene = ReadNuScenesScene(o.dir, o.scene);
  if (!scene.ok()) return Fail(what, scene.status());
  StatusOr<NuScenesLog> log = NuScenesSceneToLog(*scene);
  if (!log.ok()) return Fail(what, log.status());
  if (const Status s = WriteConvertedLog(what, log->invalid_record_messages, &log->header, log->records, o.out,
                                         progress.get());
      !s.ok()) {
    return Fail(what, s);
  }
  if (!o.reference.empty()) {
    if (const Status s = WriteFile(o.reference, FormatTum3d(scene->ground_truth.ego_poses)); !s.ok()) return Fail(what, s);
  }

  const NuScenesSensorData& data = scene->sensor_data;
  size_t detections = 0;
  for (const NuScenesRadarSweep& s : data.sweeps) detections += s.scan.detections.size();
  const double duration_s = NanosToSeconds(data.sweeps.back().stamp_ns - data.sweeps.front().stamp_ns);
  const std::string& vehicle_id = log->header.vehicles(0).vehicle_id();
  if (g.json) {
    PrintJson({{"log", o.out}, {"reference", o.reference}, {"scene", data.scene_name}, {"vehicle_id", vehicle_id},
               {"radars", data.rig.radars.size()}, {"scans", data.sweeps.size()}, {"cycles", data.samples.size()},
               {"detections", detections}, {"duration_s", duration_s},
               {"ego_poses", scene->ground_truth.ego_poses.size()}, {"boxes", scene->ground_truth.boxes.size()},
               {"records_failing_validation", log->invalid_records}});
  } else {
    std::printf("wrote %zu scans (%zu detections, %zu cycles, %.1f s) of vehicle %s to %s; ground truth: %zu ego "
                "poses, %zu boxes%s%s\n", data.sweeps.size(), detections, data.samples.size(), duration_s,
                vehicle_id.c_str(), o.out.c_str(), scene->ground_truth.ego_poses.size(),
                scene->ground_truth.boxes.size(), o.reference.empty() ? "" : "; reference trajectory in ",
                o.reference.c_str());
  }
  return log->invalid_records > 0 ? 3 : 0;
}

int DatasetCarmen(const Global& g, const DatasetCarmenOptions& o) {
  const char* what = "dataset carmen";
  if (o.out.empty()) return Fail(what, InvalidArgument("-o/--out LOG is required")) + 1;
  if (o.vehicles > 1 && !o.reference.empty()) {
    return Fail(what, InvalidArgument("--reference writes one vehicle's trajectory; with --vehicles use --truth")) + 1;
  }
  const auto progress = ReadingProgress(g, what, o.log);
  StatusOr<CarmenLog> carmen = ReadCarmenLog(o.log);
  if (!carmen.ok()) return Fail(what, carmen.status());
  CarmenOdometryOptions odometry;
  odometry.seed = o.odom_noise_seed;
  odometry.rate_hz = o.odom_rate_hz;
  if (o.gyro_bias_degps >= 0.0) odometry.gyro_bias_min_degps = odometry.gyro_bias_max_degps = o.gyro_bias_degps;
  if (o.scale_error >= 0.0) odometry.scale_error_min = odometry.scale_error_max = o.scale_error;
  CarmenFleetOptions fleet;
  fleet.vehicles = o.vehicles;
  fleet.overlap = o.overlap;
  fleet.unknown_frames = o.unknown_frames_seed >= 0;
  fleet.frames_seed = fleet.unknown_frames ? static_cast<uint32_t>(o.unknown_frames_seed) : 0;
  StatusOr<CarmenConversion> log = CarmenToLog(*carmen, odometry, fleet);
  if (!log.ok()) return Fail(what, log.status());
  if (const Status s = WriteConvertedLog(what, log->invalid_record_messages, &log->header, log->records, o.out,
                                         progress.get());
      !s.ok()) {
    return Fail(what, s);
  }
  if (!o.reference.empty()) {
    const Status s = WriteFile(o.reference, FormatCarmenTum(log->vehicles.front().reference));
    if (!s.ok()) return Fail(what, s);
  }
  if (!o.truth.empty()) {
    const std::string scenario = CarmenVehicleId(carmen->name);
    const Status s = WriteFile(o.truth, FormatCarmenTruth(*log, scenario, o.odom_noise_seed));
    if (!s.ok()) return Fail(what, s);
  }

  const double duration_s =
      NanosToSeconds(log->timing.scan_stamps_ns.back() - log->timing.scan_stamps_ns.front());
  const v1::RadarMount& mount = log->header.vehicles(0).rig().radars(0);
  const CarmenVehicleConversion& first = log->vehicles.front();
  nlohmann::json skipped = nlohmann::json::object();
  std::string skipped_text;
  for (const auto& [type, count] : carmen->skipped) {
    skipped[type] = count;
    skipped_text += (skipped_text.empty() ? "" : ", ") + type + " " + std::to_string(count);
  }
  constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
  nlohmann::json vehicles = nlohmann::json::array();
  for (const CarmenVehicleConversion& v : log->vehicles) {
    nlohmann::json j = {{"id", v.vehicle_id}, {"first_scan", v.stretch.begin}, {"last_scan", v.stretch.end - 1},
                        {"scans", v.scans},
                        {"duration_s", NanosToSeconds(v.reference.back().stamp_ns - v.reference.front().stamp_ns)},
                        {"time_shift_s", NanosToSeconds(v.time_shift_ns)}, {"odom_noise_seed", v.odometry_seed},
                        {"wheel_scale_error", v.odometry.scale_error},
                        {"gyro_bias_degps", v.odometry.gyro_bias_radps * kDegPerRad}};
    if (fleet.unknown_frames) {
      j["T_carmen_frame"] = {{"x_m", v.T_carmen_frame.x_m()}, {"y_m", v.T_carmen_frame.y_m()},
                             {"yaw_rad", v.T_carmen_frame.yaw_rad()}};
    }
    vehicles.push_back(std::move(j));
  }
  if (g.json) {
    PrintJson({{"log", o.out}, {"reference", o.reference}, {"truth", o.truth}, {"name", carmen->name},
               {"vehicle_id", first.vehicle_id},
               {"laser_message", carmen->laser_message}, {"scans", log->scans},
               {"beams_per_scan", carmen->scans.front().ranges_m.size()},
               {"detections", log->detections}, {"dropped_no_return", log->dropped_no_return},
               {"max_range_m", mount.max_range_m()}, {"skipped_lines", skipped},
               {"reference_from_laser_pose", carmen->reference_from_laser_pose},
               {"odometry_samples", first.odometry.samples.size()},
               {"odom_noise_seed", o.odom_noise_seed}, {"wheel_scale_error", first.odometry.scale_error},
               {"gyro_bias_degps", first.odometry.gyro_bias_radps * kDegPerRad},
               {"stamps_from_logger_time", carmen->logger_time_stamps}, {"scans_without_stamp", log->timing.unstamped},
               {"stamps_raised", log->timing.raised_stamps}, {"stamps_rebuilt", log->timing.rebuilt},
               {"duration_s", duration_s}, {"records", log->records.size()},
               {"records_failing_validation", log->invalid_records}, {"overlap", o.overlap},
               {"unknown_frames", fleet.unknown_frames}, {"vehicles", vehicles}});
  } else {
    std::string stamps;
    if (carmen->logger_time_stamps > 0) {
      stamps += "; " + std::to_string(carmen->logger_time_stamps) + " stamps from logger_time (ipc_time 0)";
    }
    if (log->timing.unstamped > 0) stamps += "; " + std::to_string(log->timing.unstamped) + " scans without a stamp";
    if (log->timing.rebuilt) {
      stamps += "; stamps rebuilt from the motion (the log's are too coarse or missing)";
    } else if (log->timing.raised_stamps > 0) {
      stamps += "; " + std::to_string(log->timing.raised_stamps) + " stamps raised to keep time increasing";
    }
    if (log->vehicles.size() == 1) {
      std::printf("wrote %zu scans (%s, %zu beams; %zu detections, %zu no-return readings dropped, %.1f s) and %zu "
                  "odometry steps (seed %u: wheel scale error %+.2f %%, gyro bias %+.3f deg/s) of vehicle %s to %s%s%s%s"
                  "%s; lines not used: %s\n",
                  log->scans, carmen->laser_message.c_str(), carmen->scans.front().ranges_m.size(), log->detections,
                  log->dropped_no_return, duration_s, first.odometry.samples.size(), o.odom_noise_seed,
                  100.0 * first.odometry.scale_error, first.odometry.gyro_bias_radps * kDegPerRad,
                  first.vehicle_id.c_str(), o.out.c_str(), o.reference.empty() ? "" : "; reference trajectory in ",
                  o.reference.c_str(), stamps.c_str(),
                  carmen->reference_from_laser_pose ? "; reference from laser_pose (robot_pose disagrees)" : "",
                  skipped_text.empty() ? "none" : skipped_text.c_str());
    } else {
      std::printf("wrote %zu scans of %zu (%s, %zu beams; %zu detections, %zu no-return readings dropped) as %zu "
                  "vehicles on overlapping stretches (overlap %g), all starting at the first scan's stamp, to %s%s%s%s"
                  "%s; lines not used: %s\n",
                  log->scans, carmen->scans.size(), carmen->laser_message.c_str(),
                  carmen->scans.front().ranges_m.size(), log->detections, log->dropped_no_return,
                  log->vehicles.size(), o.overlap, o.out.c_str(), o.truth.empty() ? "" : "; truth in ", o.truth.c_str(),
                  stamps.c_str(),
                  carmen->reference_from_laser_pose ? "; reference from laser_pose (robot_pose disagrees)" : "",
                  skipped_text.empty() ? "none" : skipped_text.c_str());
      for (const CarmenVehicleConversion& v : log->vehicles) {
        std::printf("  %s: scans %zu-%zu (%zu, %.1f s, shifted by %+.1f s), %zu odometry steps (seed %u: wheel scale "
                    "error %+.2f %%, gyro bias %+.3f deg/s)",
                    v.vehicle_id.c_str(), v.stretch.begin, v.stretch.end - 1, v.scans,
                    NanosToSeconds(v.reference.back().stamp_ns - v.reference.front().stamp_ns),
                    NanosToSeconds(v.time_shift_ns), v.odometry.samples.size(), v.odometry_seed,
                    100.0 * v.odometry.scale_error, v.odometry.gyro_bias_radps * kDegPerRad);
        if (fleet.unknown_frames) {
          std::printf("; own frame at x %.2f m, y %.2f m, yaw %.3f rad in the CARMEN frame", v.T_carmen_frame.x_m(),
                      v.T_carmen_frame.y_m(), v.T_carmen_frame.yaw_rad());
        }
        std::printf("\n");
      }
    }
  }
  return log->invalid_records > 0 ? 3 : 0;
}

}  // namespace fleetslam::cli
