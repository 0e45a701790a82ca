#include "client/dataset/nuscenes_log.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <unordered_map>

#include "api/translate.h"
#include "client/log_file.h"
#include "core/common/identifier.h"
#include "core/sensor/message_validation.h"

namespace fleetslam {
namespace {

constexpr int kMaxListedInvalidRecords = 5;

v1::TruthPose TruthPoseToProto(const NuScenesEgoPose& pose) {
  v1::TruthPose p;
  p.set_stamp_ns(pose.stamp_ns);
  *p.mutable_t_world_vehicle() = PoseToProto(pose.T_global_vehicle);
  return p;
}

StatusOr<NuScenesEgoPose> TruthPoseFromProto(const std::string& field, const v1::TruthPose& p) {
  StatusOr<Eigen::Isometry3d> T = PoseFromProto(field + ".T_world_vehicle", p.t_world_vehicle());
  if (!T.ok()) return T.status();
  return NuScenesEgoPose{p.stamp_ns(), *T};
}

// The API has no NaN: an rms the sensor reports as invalid (code 0x1F, NaN in core) is 0, "not reported".
void ZeroInvalidRms(v1::RadarScan* scan) {
  for (v1::RadarDetection& d : *scan->mutable_detections()) {
    if (!d.has_ars408()) continue;
    v1::Ars408Cluster* a = d.mutable_ars408();
    if (!std::isfinite(a->x_rms_m())) a->set_x_rms_m(0.0);
    if (!std::isfinite(a->y_rms_m())) a->set_y_rms_m(0.0);
    if (!std::isfinite(a->vx_rms_mps())) a->set_vx_rms_mps(0.0);
    if (!std::isfinite(a->vy_rms_mps())) a->set_vy_rms_mps(0.0);
  }
}

v1::AnnotatedBox BoxToProto(const NuScenesBox& b) {
  v1::AnnotatedBox p;
  p.set_instance_token(b.instance_token);
  p.set_category(b.category);
  p.set_cycle_id(b.sample_token);
  p.set_stamp_ns(b.stamp_ns);
  p.mutable_center_world_m()->set_x(b.center_global_m.x());
  p.mutable_center_world_m()->set_y(b.center_global_m.y());
  p.mutable_center_world_m()->set_z(b.center_global_m.z());
  p.mutable_size_m()->set_x(b.size_m.x());
  p.mutable_size_m()->set_y(b.size_m.y());
  p.mutable_size_m()->set_z(b.size_m.z());
  p.set_yaw_world_rad(b.yaw_global_rad);
  if (b.velocity_global_mps) {
    p.mutable_velocity_world_mps()->set_x_mps(b.velocity_global_mps->x());
    p.mutable_velocity_world_mps()->set_y_mps(b.velocity_global_mps->y());
  }
  return p;
}

NuScenesBox BoxFromProto(const v1::AnnotatedBox& p) {
  NuScenesBox b;
  b.instance_token = p.instance_token();
  b.category = p.category();
  b.sample_token = p.cycle_id();
  b.stamp_ns = p.stamp_ns();
  b.center_global_m = Eigen::Vector3d(p.center_world_m().x(), p.center_world_m().y(), p.center_world_m().z());
  b.size_m = Eigen::Vector3d(p.size_m().x(), p.size_m().y(), p.size_m().z());
  b.yaw_global_rad = p.yaw_world_rad();
  if (p.has_velocity_world_mps()) {
    b.velocity_global_mps = Eigen::Vector2d(p.velocity_world_mps().x_mps(), p.velocity_world_mps().y_mps());
  }
  return b;
}

}  // namespace

std::string NuScenesVehicleId(const std::string& scene_name) { return SanitizeIdentifier("nuscenes-" + scene_name); }

StatusOr<NuScenesLog> NuScenesSceneToLog(const NuScenesScene& scene) {
  const NuScenesSensorData& data = scene.sensor_data;
  const NuScenesGroundTruth& gt = scene.ground_truth;
  if (gt.sweep_ego_poses.size() != data.sweeps.size()) {
    return InvalidArgument("scene " + data.scene_name + ": " + std::to_string(gt.sweep_ego_poses.size()) +
                           " sweep ego poses for " + std::to_string(data.sweeps.size()) + " sweeps");
  }
  VehicleDescription vehicle;
  vehicle.vehicle_id = NuScenesVehicleId(data.scene_name);
  vehicle.rig = data.rig;
  FLEETSLAM_RETURN_IF_ERROR(ValidateVehicleDescription(vehicle).WithContext("scene " + data.scene_name));

  NuScenesLog log;
  v1::LogHeader& header = log.header;
  header.set_description("nuScenes " + data.scene_name + ": " + std::to_string(data.rig.radars.size()) +
                         " ARS 408-21 radars; ground truth (ego poses, annotated boxes) for evaluation only");
  *header.add_vehicles() = ToProto(vehicle);
  v1::EvaluationTruth& truth = *header.mutable_ground_truth();
  truth.set_dataset("nuscenes");
  truth.set_scene(data.scene_name);
  truth.set_vehicle_id(vehicle.vehicle_id);
  for (const NuScenesEgoPose& p : gt.ego_poses) *truth.add_ego_poses() = TruthPoseToProto(p);
  for (const NuScenesSample& s : data.samples) {
    v1::EvaluationCycle& c = *truth.add_cycles();
    c.set_cycle_id(s.token);
    c.set_stamp_ns(s.stamp_ns);
  }
  for (const NuScenesBox& b : gt.boxes) *truth.add_boxes() = BoxToProto(b);

  const MessageLimits limits;
  uint64_t seq = 0;
  for (size_t i = 0; i < data.sweeps.size(); ++i) {
    const NuScenesRadarSweep& sweep = data.sweeps[i];
    v1::LogRecord& record = log.records.emplace_back();
    record.set_vehicle_id(vehicle.vehicle_id);
    record.set_cycle_id(sweep.sample_token);
    *record.mutable_message() = ToProto(SensorMessage{++seq, sweep.stamp_ns, sweep.scan});
    ZeroInvalidRms(record.mutable_message()->mutable_radar_scan());
    // What the server checks, on what it would receive.
    StatusOr<SensorMessage> sent = FromProto(record.message());
    const Status valid = sent.ok() ? ValidateSensorMessage(vehicle.rig, *sent, limits) : sent.status();
    if (!valid.ok() && ++log.invalid_records <= kMaxListedInvalidRecords) {
      log.invalid_record_messages.push_back(sweep.filename + " (seq " + std::to_string(seq) + "): " + valid.message());
    }
    v1::MeasurementPose& pose = *truth.add_measurement_poses();
    pose.set_seq(seq);
    *pose.mutable_pose() = TruthPoseToProto(gt.sweep_ego_poses[i]);
  }
  return log;
}

StatusOr<NuScenesScene> NuScenesSceneFromLog(const v1::LogHeader& header, const std::vector<v1::LogRecord>& records) {
  if (!header.has_ground_truth()) {
    return FailedPrecondition("the log has no ground truth (LogHeader.ground_truth); convert the dataset with "
                              "`fleetslam dataset nuscenes` to keep it");
  }
  const v1::EvaluationTruth& truth = header.ground_truth();
  NuScenesScene scene;
  NuScenesSensorData& data = scene.sensor_data;
  NuScenesGroundTruth& gt = scene.ground_truth;
  data.scene_name = truth.scene();
  const v1::Vehicle* vehicle = nullptr;
  for (const v1::Vehicle& v : header.vehicles()) {
    if (v.vehicle_id() == truth.vehicle_id()) vehicle = &v;
  }
  if (!vehicle) {
    return InvalidArgument("ground_truth.vehicle_id: \"" + truth.vehicle_id() + "\" is not in LogHeader.vehicles");
  }
  StatusOr<VehicleDescription> description = FromProto(*vehicle);
  if (!description.ok()) return description.status().WithContext("vehicle " + vehicle->vehicle_id());
  data.rig = description->rig;

  for (int i = 0; i < truth.ego_poses_size(); ++i) {
    StatusOr<NuScenesEgoPose> p = TruthPoseFromProto("ground_truth.ego_poses[" + std::to_string(i) + "]", truth.ego_poses(i));
    if (!p.ok()) return p.status();
    if (!gt.ego_poses.empty() && p->stamp_ns < gt.ego_poses.back().stamp_ns) {
      return InvalidArgument("ground_truth.ego_poses[" + std::to_string(i) + "].stamp_ns: not time-ordered");
    }
    gt.ego_poses.push_back(*p);
  }
  std::unordered_map<uint64_t, const v1::DetectionLabels*> labels_of_seq;
  for (const v1::DetectionLabels& l : truth.detection_labels()) labels_of_seq[l.seq()] = &l;
  gt.static_label = truth.static_label();
  std::unordered_map<uint64_t, NuScenesEgoPose> pose_of_seq;
  for (int i = 0; i < truth.measurement_poses_size(); ++i) {
    const v1::MeasurementPose& m = truth.measurement_poses(i);
    StatusOr<NuScenesEgoPose> p = TruthPoseFromProto("ground_truth.measurement_poses[" + std::to_string(i) + "].pose", m.pose());
    if (!p.ok()) return p.status();
    pose_of_seq[m.seq()] = *p;
  }
  std::map<std::string, size_t> sample_index;
  for (int i = 0; i < truth.cycles_size(); ++i) {
    const v1::EvaluationCycle& c = truth.cycles(i);
    if (c.cycle_id().empty() || !sample_index.emplace(c.cycle_id(), data.samples.size()).second) {
      return InvalidArgument("ground_truth.cycles[" + std::to_string(i) + "].cycle_id: empty or repeated");
    }
    data.samples.push_back({c.cycle_id(), c.stamp_ns(), {}});
  }
  for (const v1::AnnotatedBox& b : truth.boxes()) gt.boxes.push_back(BoxFromProto(b));

  for (size_t i = 0; i < records.size(); ++i) {
    const v1::LogRecord& record = records[i];
    if (record.vehicle_id() != truth.vehicle_id() || !record.message().has_radar_scan()) continue;
    const std::string what = "record " + std::to_string(i) + " (seq " + std::to_string(record.message().seq()) + ")";
    StatusOr<SensorMessage> message = FromProto(record.message());
    if (!message.ok()) return message.status().WithContext(what);
    const auto pose = pose_of_seq.find(message->seq);
    if (pose == pose_of_seq.end()) {  // measured outside the reference's span (whole drives): not evaluated
      ++gt.sweeps_without_pose;
      continue;
    }
    if (!data.sweeps.empty() && message->stamp_ns < data.sweeps.back().stamp_ns) {
      return InvalidArgument(what + ": radar records are not time-ordered");
    }
    NuScenesRadarSweep sweep;
    sweep.scan = std::get<RadarScan>(std::move(message->payload));
    sweep.channel = sweep.scan.sensor_id;
    if (!data.rig.FindRadar(sweep.channel)) {
      return InvalidArgument(what + ": radar_scan.sensor_id \"" + sweep.channel + "\" is not a radar of the rig");
    }
    sweep.stamp_ns = message->stamp_ns;
    sweep.sample_token = record.cycle_id();
    if (!sweep.sample_token.empty()) {
      const auto sample = sample_index.find(sweep.sample_token);
      if (sample == sample_index.end()) {
        return InvalidArgument(what + ": cycle_id \"" + sweep.sample_token + "\" is not in ground_truth.cycles");
      }
      data.samples[sample->second].sweep_indices.push_back(static_cast<int>(data.sweeps.size()));
    }
    if (!labels_of_seq.empty()) {
      const auto labels = labels_of_seq.find(message->seq);
      std::vector<int32_t>& l = gt.sweep_detection_labels.emplace_back();
      if (labels != labels_of_seq.end()) {
        if (labels->second->labels_size() != static_cast<int>(sweep.scan.detections.size())) {
          return InvalidArgument(what + ": " + std::to_string(labels->second->labels_size()) +
                                 " ground_truth.detection_labels for " + std::to_string(sweep.scan.detections.size()) +
                                 " detections");
        }
        l.assign(labels->second->labels().begin(), labels->second->labels().end());
      }
    }
    data.sweeps.push_back(std::move(sweep));
    gt.sweep_ego_poses.push_back(pose->second);
  }
  if (data.sweeps.empty()) {
    return InvalidArgument("the log has no radar records of ground_truth.vehicle_id \"" + truth.vehicle_id() + "\"");
  }
  return scene;
}

StatusOr<NuScenesScene> ReadNuScenesSceneFromLog(const std::string& path) {
  StatusOr<std::unique_ptr<LogReader>> reader = LogReader::Open(path);
  if (!reader.ok()) return reader.status();
  std::vector<v1::LogRecord> records;
  for (v1::LogRecord record; (*reader)->Next(&record);) records.push_back(record);
  if (!(*reader)->status().ok()) return (*reader)->status();
  StatusOr<NuScenesScene> scene = NuScenesSceneFromLog((*reader)->header(), records);
  if (!scene.ok()) return scene.status().WithContext(path);
  return scene;
}

std::string FormatTum3d(const std::vector<NuScenesEgoPose>& poses) {
  std::string out;
  char line[256];
  for (const NuScenesEgoPose& p : poses) {
    const Eigen::Vector3d& t = p.T_global_vehicle.translation();
    const Eigen::Quaterniond q(p.T_global_vehicle.rotation());
    std::snprintf(line, sizeof(line), "%lld.%09lld %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n",
                  static_cast<long long>(p.stamp_ns / 1'000'000'000), static_cast<long long>(p.stamp_ns % 1'000'000'000),
                  t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    out += line;
  }
  return out;
}

}  // namespace fleetslam
