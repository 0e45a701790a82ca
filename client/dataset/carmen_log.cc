#include "client/dataset/carmen_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "api/translate.h"
#include "core/common/identifier.h"
#include "core/common/math.h"
#include "core/sensor/message_validation.h"

namespace fleetslam {
namespace {

constexpr int kMaxListedInvalidRecords = 5;
constexpr double kLaserRangeRmsM = 0.03;  // SICK LMS 2xx class scanner, a few centimetres
constexpr double kFrameOffsetM = 50.0;    // unknown frames: the largest translation of a vehicle's frame

RadarMount LaserMount(const CarmenLog& log, const CarmenTiming& timing) {
  RadarMount m;
  m.sensor_id = kCarmenLaserId;
  m.model = RadarModel::kGenericRange;
  const CarmenLaserOffset offset = CarmenLaserMountOffset(log);
  m.T_vehicle_sensor.translation() = Eigen::Vector3d(offset.x_m, offset.y_m, 0.0);
  m.T_vehicle_sensor.linear() = Eigen::AngleAxisd(offset.theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Symmetric about the laser's x axis and wide enough for every beam (FLASER: 180 deg).
  double half_fov = 0.0;
  for (const CarmenScan& s : log.scans) {
    const double last = s.angle_min_rad + static_cast<double>(s.ranges_m.size() - 1) * s.angle_increment_rad;
    half_fov = std::max({half_fov, std::abs(s.angle_min_rad), std::abs(last)});
  }
  m.azimuth_fov_rad = std::min(2.0 * half_fov, 2.0 * kPi);
  m.min_range_m = 0.0;
  m.max_range_m = CarmenMaxRangeM(log);
  // The scans' median interval (the corrected logs keep one scan every few seconds), within the API's range.
  std::vector<int64_t> dt;
  for (size_t i = 1; i < timing.scan_stamps_ns.size(); ++i) dt.push_back(timing.scan_stamps_ns[i] - timing.scan_stamps_ns[i - 1]);
  double cycle_s = 0.2;
  if (!dt.empty()) {
    std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
    cycle_s = 1e-9 * static_cast<double>(dt[dt.size() / 2]);
  }
  m.cycle_time_s = std::clamp(cycle_s, 0.01, 10.0);
  m.range_rms_m = kLaserRangeRmsM;
  m.azimuth_rms_rad = log.scans.front().angle_increment_rad / std::sqrt(12.0);  // beam quantisation
  return m;
}

v1::TruthPose TruthPose(const CarmenReferencePose& p) {
  v1::TruthPose t;
  t.set_stamp_ns(p.stamp_ns);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.x_m, p.y_m, 0.0);
  T.linear() = Eigen::AngleAxisd(p.theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  *t.mutable_t_world_vehicle() = PoseToProto(T);
  return t;
}

// A reference pose moved into another frame: T_frame_carmen * pose.
CarmenReferencePose InFrame(const Rigid2d& T_frame_carmen, const CarmenReferencePose& p) {
  const Rigid2d T = T_frame_carmen * Rigid2d({p.x_m, p.y_m}, p.theta_rad);
  return {p.stamp_ns, T.x_m(), T.y_m(), T.yaw_rad()};
}

}  // namespace

std::string CarmenVehicleId(const std::string& log_name) { return SanitizeIdentifier("carmen-" + log_name); }

std::vector<CarmenStretch> CarmenStretches(size_t scans, int vehicles, double overlap) {
  std::vector<CarmenStretch> out;
  if (vehicles < 1) return out;
  const size_t k_count = static_cast<size_t>(vehicles);
  const auto o =
      static_cast<long long>(std::llround(overlap * static_cast<double>(scans) / static_cast<double>(k_count) / 2.0));
  const auto n = static_cast<long long>(scans);
  for (size_t k = 0; k < k_count; ++k) {
    const auto begin = static_cast<long long>(k * scans / k_count) - o;
    const auto end = static_cast<long long>((k + 1) * scans / k_count) + o;
    out.push_back({static_cast<size_t>(std::clamp(begin, 0LL, n)), static_cast<size_t>(std::clamp(end, 0LL, n))});
  }
  return out;
}

uint32_t CarmenVehicleOdometrySeed(uint32_t seed, int k) {
  if (seed == 0) return 0;
  std::seed_seq sequence{seed, static_cast<uint32_t>(k)};
  uint32_t derived = 0;
  sequence.generate(&derived, &derived + 1);
  return derived == 0 ? 1 : derived;
}

StatusOr<CarmenConversion> CarmenToLog(const CarmenLog& log, const CarmenOdometryOptions& odometry_options,
                                       const CarmenFleetOptions& fleet) {
  if (log.scans.size() < 2) return InvalidArgument(log.name + ": at least two laser scans are needed");
  if (fleet.vehicles < 1) return InvalidArgument("--vehicles must be at least 1");
  if (!(fleet.overlap >= 0.0 && fleet.overlap <= 1.0)) return InvalidArgument("--overlap must be in [0, 1]");
  const bool split = fleet.vehicles > 1;
  const std::vector<CarmenStretch> stretches = CarmenStretches(log.scans.size(), fleet.vehicles, fleet.overlap);
  for (size_t k = 0; k < stretches.size(); ++k) {
    if (stretches[k].end - stretches[k].begin < 2) {
      return InvalidArgument(log.name + ": " + std::to_string(log.scans.size()) + " scans make stretches of fewer "
                             "than two scans for " + std::to_string(fleet.vehicles) + " vehicles");
    }
  }
  CarmenConversion out;
  StatusOr<CarmenTiming> timing = CarmenScanTimes(log.scans, odometry_options);
  if (!timing.ok()) return timing.status().WithContext(log.name);
  out.timing = *timing;
  const RadarMount mount = LaserMount(log, out.timing);

  v1::LogHeader& header = out.header;
  if (!split) {
    header.set_description("CARMEN log " + log.name + ": " + std::to_string(log.scans.size()) + " laser scans (" +
                           log.laser_message + ") as a generic range sensor; odometry from the reference poses (seed " +
                           std::to_string(odometry_options.seed) + "); reference poses for evaluation only" +
                           (fleet.unknown_frames ? ", in a frame of the vehicle's own" : ""));
  } else {
    char overlap[32];
    std::snprintf(overlap, sizeof(overlap), "%g", fleet.overlap);
    header.set_description("CARMEN log " + log.name + ": " + std::to_string(log.scans.size()) + " laser scans (" +
                           log.laser_message + ") as a generic range sensor, split into " +
                           std::to_string(fleet.vehicles) + " vehicles of overlapping stretches (overlap " + overlap +
                           "), each re-timed to start at the first scan; odometry from the reference poses (seed " +
                           std::to_string(odometry_options.seed) + ", one derived per vehicle); reference poses for "
                           "evaluation only" + (fleet.unknown_frames ? ", each vehicle's in its own frame" : ""));
  }
  std::mt19937 frames_random(fleet.frames_seed);
  std::uniform_real_distribution<double> offset_m(-kFrameOffsetM, kFrameOffsetM), offset_rad(-kPi, kPi);

  const MessageLimits limits;
  const int64_t first_stamp_ns = out.timing.scan_stamps_ns.front();
  std::vector<v1::LogRecord> records;
  for (size_t k = 0; k < stretches.size(); ++k) {
    CarmenVehicleConversion& v = out.vehicles.emplace_back();
    v.stretch = stretches[k];
    VehicleDescription vehicle;
    if (split) {
      const std::string suffix = "-" + std::to_string(k);
      vehicle.vehicle_id = CarmenVehicleId(log.name).substr(0, kMaxIdentifierLength - suffix.size()) + suffix;
    } else {
      vehicle.vehicle_id = CarmenVehicleId(log.name);
    }
    v.vehicle_id = vehicle.vehicle_id;
    vehicle.rig.radars.push_back(mount);
    FLEETSLAM_RETURN_IF_ERROR(ValidateVehicleDescription(vehicle).WithContext(log.name));
    *header.add_vehicles() = ToProto(vehicle);
    if (fleet.unknown_frames) {
      const double x_m = offset_m(frames_random), y_m = offset_m(frames_random);
      v.T_carmen_frame = Rigid2d({x_m, y_m}, offset_rad(frames_random));
    }
    const Rigid2d T_frame_carmen = v.T_carmen_frame.inverse();

    // The stretch's scans and stamps, re-timed to start at the log's first scan.
    const std::vector<CarmenScan> scans(log.scans.begin() + static_cast<std::ptrdiff_t>(v.stretch.begin),
                                        log.scans.begin() + static_cast<std::ptrdiff_t>(v.stretch.end));
    v.time_shift_ns = first_stamp_ns - out.timing.scan_stamps_ns[v.stretch.begin];
    std::vector<int64_t> stamps_ns(out.timing.scan_stamps_ns.begin() + static_cast<std::ptrdiff_t>(v.stretch.begin),
                                   out.timing.scan_stamps_ns.begin() + static_cast<std::ptrdiff_t>(v.stretch.end));
    for (int64_t& t : stamps_ns) t += v.time_shift_ns;
    CarmenOdometryOptions vehicle_odometry = odometry_options;
    vehicle_odometry.seed =
        split ? CarmenVehicleOdometrySeed(odometry_options.seed, static_cast<int>(k)) : odometry_options.seed;
    v.odometry_seed = vehicle_odometry.seed;
    v.odometry = MakeCarmenOdometry(scans, stamps_ns, vehicle_odometry);

    v1::EvaluationTruth& truth = split ? *header.add_vehicle_ground_truth() : *header.mutable_ground_truth();
    truth.set_dataset("carmen");
    truth.set_scene(log.name);
    truth.set_vehicle_id(vehicle.vehicle_id);

    uint64_t seq = 0;
    auto append = [&](int64_t stamp_ns, SensorPayload payload, const std::string& what) -> v1::LogRecord& {
      v1::LogRecord& record = records.emplace_back();
      record.set_vehicle_id(vehicle.vehicle_id);
      *record.mutable_message() = ToProto(SensorMessage{++seq, stamp_ns, std::move(payload)});
      // What the server checks, on what it would receive.
      StatusOr<SensorMessage> sent = FromProto(record.message());
      const Status valid = sent.ok() ? ValidateSensorMessage(vehicle.rig, *sent, limits) : sent.status();
      if (!valid.ok() && ++out.invalid_records <= kMaxListedInvalidRecords) {
        out.invalid_record_messages.push_back((split ? vehicle.vehicle_id + ": " : std::string()) + what + " (seq " +
                                              std::to_string(seq) + "): " + valid.message());
      }
      return record;
    };

    size_t next_sample = 0;
    const std::vector<CarmenOdometrySample>& samples = v.odometry.samples;
    for (size_t i = 0; i < scans.size(); ++i) {
      const CarmenScan& s = scans[i];
      const int64_t stamp_ns = stamps_ns[i];
      // Odometry up to and including the scan's stamp goes first (per-sensor order is what the server checks).
      for (; next_sample < samples.size() && samples[next_sample].stamp_ns <= stamp_ns; ++next_sample) {
        const CarmenOdometrySample& o = samples[next_sample];
        append(o.stamp_ns, o.wheel_speed, "wheel speed");
        append(o.stamp_ns, o.imu, "imu");
      }
      RadarScan scan;
      scan.sensor_id = mount.sensor_id;
      const double max_range_m = s.max_range_m > 0.0 ? s.max_range_m : mount.max_range_m;  // ROBOTLASER1: its own
      for (size_t b = 0; b < s.ranges_m.size(); ++b) {
        const double r = s.ranges_m[b];
        if (!(r > 0.0 && r < max_range_m)) {
          ++out.dropped_no_return;
          continue;
        }
        RadarDetection d;
        d.range_m = r;
        d.azimuth_rad = s.angle_min_rad + static_cast<double>(b) * s.angle_increment_rad;
        scan.detections.push_back(d);
      }
      out.detections += scan.detections.size();
      ++out.scans;
      ++v.scans;
      const size_t index = v.stretch.begin + i;  // in the log
      append(stamp_ns, std::move(scan), "line " + std::to_string(s.line) + " (scan " + std::to_string(index) + ")");
      const CarmenReferencePose pose{stamp_ns, s.x_m, s.y_m, s.theta_rad};
      v.reference.push_back(pose);
      const CarmenReferencePose in_frame = fleet.unknown_frames ? InFrame(T_frame_carmen, pose) : pose;
      *truth.add_ego_poses() = TruthPose(in_frame);
      v1::MeasurementPose& m = *truth.add_measurement_poses();
      m.set_seq(seq);
      *m.mutable_pose() = TruthPose(in_frame);
    }
    for (; next_sample < samples.size(); ++next_sample) {  // none: the last sample is at the last scan
      append(samples[next_sample].stamp_ns, samples[next_sample].wheel_speed, "wheel speed");
      append(samples[next_sample].stamp_ns, samples[next_sample].imu, "imu");
    }
  }
  // One time-ordered log: each vehicle's records are in time order already, so a stable sort keeps their order
  // (and, at equal stamps, the vehicles' order).
  std::stable_sort(records.begin(), records.end(), [](const v1::LogRecord& a, const v1::LogRecord& b) {
    return a.message().stamp_ns() < b.message().stamp_ns();
  });
  out.records = std::move(records);
  return out;
}

std::string FormatCarmenTum(const std::vector<CarmenReferencePose>& poses) {
  std::string out;
  char line[256];
  for (const CarmenReferencePose& p : poses) {
    std::snprintf(line, sizeof(line), "%lld.%09lld %.6f %.6f 0 0 0 %.9f %.9f\n",
                  static_cast<long long>(p.stamp_ns / 1'000'000'000), static_cast<long long>(p.stamp_ns % 1'000'000'000),
                  p.x_m, p.y_m, std::sin(0.5 * p.theta_rad), std::cos(0.5 * p.theta_rad));
    out += line;
  }
  return out;
}

}  // namespace fleetslam
