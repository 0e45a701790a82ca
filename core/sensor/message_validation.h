// Value checks for one sensor message against the vehicle's rig. Messages that fail are rejected with a
// Status naming the field by its API path ("radar_scan.detections[17].azimuth_rad: ...").
#pragma once

#include <cstddef>
#include <string>

#include "core/common/status.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

struct MessageLimits {
  std::size_t max_detections_per_scan = 4096;
  std::size_t max_points_per_cloud = 2'000'000;
  // Tolerance on the field-of-view and range checks, for detections reported right at the edge.
  double fov_tolerance_rad = 0.02;
  double range_tolerance_m = 0.5;
  // How far a message's seq may lie ahead of the vehicle's last accepted seq (0 before its first message);
  // further is rejected (INVALID_ARGUMENT naming this limit) and the stream goes on. 0 = no limit. Checked where
  // seqs are accepted (core/engine/ingest_queue.h), not per message.
  std::size_t max_seq_gap = 1'000'000;
  // How far a message's stamp may lie ahead of the server's clock (system_clock); further is rejected: no sensor
  // measures the future, and one message stamped in the year 2262 would make every later message of its sensor
  // "go back in time". Recorded logs are in the past and pass. 0 = no limit.
  double max_future_stamp_s = 3600.0;

  bool IsValid(std::string* error) const;
};

Status ValidateSensorMessage(const SensorRig& rig, const SensorMessage& message, const MessageLimits& limits);

}  // namespace fleetslam
