// A nuScenes scene (core/dataset/nuscenes_reader.h) as a fleetslam log, and back (format:
// proto/fleetslam/v1/log.proto, docs/log-format.md).
//
// Scene -> log: one vehicle, NuScenesVehicleId(scene), whose rig is the scene's ARS 408 mounts; one record
// per radar sweep, in time order, with seq 1, 2, ... and cycle_id = the sweep's sample token. Every PCD field
// travels in the RadarDetection (x, y, z as range / azimuth / elevation, the rest in Ars408Cluster); an rms
// the sensor reports as invalid (NaN in core) is written as 0, the API's "not reported". Ground truth (ego
// poses, the pose of each sweep, the samples' times, annotated boxes) goes to LogHeader.ground_truth, which
// replay and run never send or use.
// Log -> scene: the inverse, for evaluations. Not restored: the sweeps' PCD file names and is_key_frame
// (false), and rms 0 stays 0.
#pragma once

#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/dataset/nuscenes_reader.h"
#include "fleetslam/v1/log.pb.h"

namespace fleetslam {

struct NuScenesLog {
  v1::LogHeader header;
  std::vector<v1::LogRecord> records;
  // Records the server would reject under the default MessageLimits (at most 5 messages listed).
  int invalid_records = 0;
  std::vector<std::string> invalid_record_messages;
};

// "nuscenes-<scene name>", with characters outside [A-Za-z0-9._-] replaced by '-' (64 at most).
std::string NuScenesVehicleId(const std::string& scene_name);

// INVALID_ARGUMENT when the scene's rig is not a valid vehicle or a sweep has no ground-truth pose.
StatusOr<NuScenesLog> NuScenesSceneToLog(const NuScenesScene& scene);

// The scene of ground_truth.vehicle_id: its rig from LogHeader.vehicles, one sweep per radar record,
// samples from cycle_id (records without one form no sample). FAILED_PRECONDITION when the header has no
// ground truth; INVALID_ARGUMENT naming the record or field that does not fit.
StatusOr<NuScenesScene> NuScenesSceneFromLog(const v1::LogHeader& header, const std::vector<v1::LogRecord>& records);

// Reads a log file and rebuilds its scene.
StatusOr<NuScenesScene> ReadNuScenesSceneFromLog(const std::string& path);

// The TUM trajectory ("stamp_s tx ty tz qx qy qz qw" per line) of full 3D poses.
std::string FormatTum3d(const std::vector<NuScenesEgoPose>& poses);

}  // namespace fleetslam
