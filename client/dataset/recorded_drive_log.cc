#include "client/dataset/recorded_drive_log.h"

#include "api/translate.h"
#include "client/dataset/nuscenes_log.h"
#include "core/common/identifier.h"
#include "core/sensor/message_validation.h"

namespace fleetslam {
namespace {

constexpr int kMaxListedInvalidRecords = 5;
constexpr double kMaxReferenceGapS = 0.5;

v1::TruthPose TruthPose(int64_t stamp_ns, const Eigen::Isometry3d& T_world_vehicle) {
  v1::TruthPose p;
  p.set_stamp_ns(stamp_ns);
  *p.mutable_t_world_vehicle() = PoseToProto(T_world_vehicle);
  return p;
}

}  // namespace

std::string RecordedDriveVehicleId(const RecordedDrive& drive) {
  return SanitizeIdentifier(drive.dataset + "-" + drive.scene);
}

StatusOr<RecordedDriveLog> RecordedDriveToLog(const RecordedDrive& drive) {
  VehicleDescription vehicle;
  vehicle.vehicle_id = RecordedDriveVehicleId(drive);
  vehicle.rig = drive.rig;
  FLEETSLAM_RETURN_IF_ERROR(ValidateVehicleDescription(vehicle).WithContext(drive.dataset + " " + drive.scene));

  RecordedDriveLog log;
  v1::LogHeader& header = log.header;
  header.set_description(drive.description);
  *header.add_vehicles() = ToProto(vehicle);
  v1::EvaluationTruth& truth = *header.mutable_ground_truth();
  truth.set_dataset(drive.dataset);
  truth.set_scene(drive.scene);
  truth.set_vehicle_id(vehicle.vehicle_id);
  truth.set_label_scheme(drive.label_scheme);
  if (!drive.label_scheme.empty()) truth.set_static_label(drive.static_label);
  for (const ReferencePose& p : drive.reference) *truth.add_ego_poses() = TruthPose(p.stamp_ns, p.T_world_vehicle);

  const MessageLimits limits;
  uint64_t seq = 0;
  int64_t previous_stamp_ns = 0;
  for (const RecordedMessage& m : drive.messages) {
    if (m.stamp_ns < previous_stamp_ns) {
      return InvalidArgument("message " + std::to_string(seq + 1) + ": stamps not time-ordered");
    }
    previous_stamp_ns = m.stamp_ns;
    const SensorMessage message{++seq, m.stamp_ns, m.payload};
    v1::LogRecord& record = log.records.emplace_back();
    record.set_vehicle_id(vehicle.vehicle_id);
    *record.mutable_message() = ToProto(message);
    // What the server checks, on what it would receive.
    StatusOr<SensorMessage> sent = FromProto(record.message());
    const Status valid = sent.ok() ? ValidateSensorMessage(vehicle.rig, *sent, limits) : sent.status();
    if (!valid.ok() && ++log.invalid_records <= kMaxListedInvalidRecords) {
      log.invalid_record_messages.push_back(SensorKey(message) + " seq " + std::to_string(seq) + ": " +
                                            valid.message());
    }
    if (const auto* scan = std::get_if<RadarScan>(&m.payload)) {
      ++log.radar_scans;
      log.detections += scan->detections.size();
      if (const auto T = InterpolateReference(drive.reference, m.stamp_ns, kMaxReferenceGapS)) {
        v1::MeasurementPose& pose = *truth.add_measurement_poses();
        pose.set_seq(seq);
        *pose.mutable_pose() = TruthPose(m.stamp_ns, *T);
      }
      if (!m.detection_labels.empty()) {
        if (m.detection_labels.size() != scan->detections.size()) {
          return InvalidArgument("message " + std::to_string(seq) + ": " + std::to_string(m.detection_labels.size()) +
                                 " labels for " + std::to_string(scan->detections.size()) + " detections");
        }
        v1::DetectionLabels& labels = *truth.add_detection_labels();
        labels.set_seq(seq);
        for (const int32_t label : m.detection_labels) {
          labels.add_labels(label);
          if (label != drive.static_label) ++log.labelled_moving;
        }
      }
    } else if (std::holds_alternative<WheelSpeed>(m.payload)) {
      ++log.wheel_speeds;
    } else if (std::holds_alternative<Imu>(m.payload)) {
      ++log.imus;
    }
  }
  return log;
}

std::string FormatReferenceTum(const std::vector<ReferencePose>& reference) {
  std::vector<NuScenesEgoPose> poses;
  poses.reserve(reference.size());
  for (const ReferencePose& p : reference) poses.push_back({p.stamp_ns, p.T_world_vehicle});
  return FormatTum3d(poses);
}

}  // namespace fleetslam
