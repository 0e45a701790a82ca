// A RecordedDrive (core/dataset/recorded_drive.h: nuScenes sweeps, RadarScenes) as a fleetslam log
// (docs/log-format.md): one vehicle, RecordedDriveVehicleId(drive), whose rig is the drive's; one record per
// message in time order with seq 1, 2, ...; the reference trajectory, the pose of each radar record (the
// reference interpolated at its stamp) and the per-detection labels go to LogHeader.ground_truth only, which
// replay and run never send or use.
#pragma once

#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/dataset/recorded_drive.h"
#include "fleetslam/v1/log.pb.h"

namespace fleetslam {

struct RecordedDriveLog {
  v1::LogHeader header;
  std::vector<v1::LogRecord> records;
  size_t radar_scans = 0, detections = 0, wheel_speeds = 0, imus = 0;
  size_t labelled_moving = 0;  // detections labelled as a moving road user (when the drive has labels)
  // Records the server would reject under the default MessageLimits (at most 5 messages listed).
  int invalid_records = 0;
  std::vector<std::string> invalid_record_messages;
};

// "<dataset>-<scene>" with characters outside [A-Za-z0-9._-] replaced by '-' (64 at most).
std::string RecordedDriveVehicleId(const RecordedDrive& drive);

// INVALID_ARGUMENT when the rig is not a valid vehicle, the messages are not time-ordered, or a radar
// record's labels do not match its detections.
StatusOr<RecordedDriveLog> RecordedDriveToLog(const RecordedDrive& drive);

// The reference as a TUM trajectory ("stamp_s tx ty tz qx qy qz qw" per line).
std::string FormatReferenceTum(const std::vector<ReferencePose>& reference);

}  // namespace fleetslam
