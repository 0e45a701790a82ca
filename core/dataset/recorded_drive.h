// A whole recorded drive as the readers of drive-length extracts hand it over (nuScenes sweeps with CAN,
// nuscenes_sweeps_reader.h; RadarScenes, radarscenes_reader.h): the rig, every message the vehicle would have
// streamed (radar scans with their own stamps, wheel speed, IMU), time-ordered, and the dataset's reference
// trajectory and per-detection labels, which are for evaluation only and never become an estimator input.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

struct ReferencePose {
  int64_t stamp_ns = 0;
  Eigen::Isometry3d T_world_vehicle = Eigen::Isometry3d::Identity();
};

struct RecordedMessage {
  int64_t stamp_ns = 0;
  SensorPayload payload;
  // Radar scans only: the dataset's class of each detection (RecordedDrive::label_scheme says how to read it),
  // one per detection in order; empty when the dataset labels none.
  std::vector<int32_t> detection_labels;
};

struct RecordedDrive {
  std::string dataset;      // e.g. "nuscenes-sweeps", "radarscenes"
  std::string scene;        // the dataset's name of the drive, e.g. "scene-0061", "105"
  std::string description;  // what the extract holds and how it was read, one line
  SensorRig rig;
  std::vector<RecordedMessage> messages;  // time-ordered; equal stamps keep the reader's order
  std::vector<ReferencePose> reference;   // time-ordered, the dataset's world frame
  std::string label_scheme;               // "" when no detection is labelled
  int32_t static_label = -1;              // the scheme's label of static detections (every other is moving)
};

// The extracts give times in seconds from the start of the drive, beginning at 0; the API wants stamps > 0.
// A drive's stamps are kRelativeDriveEpochNs + t: the first second of a log is empty.
inline constexpr int64_t kRelativeDriveEpochNs = 1'000'000'000;
int64_t RelativeSecondsToStampNs(double t_s);

// Stable sort by stamp.
void SortByStamp(std::vector<RecordedMessage>* messages);

// The reference at `stamp_ns`: linear in position, spherical-linear in rotation between the neighbouring
// poses; nullopt outside the reference's span or across a gap longer than `max_gap_s`.
std::optional<Eigen::Isometry3d> InterpolateReference(const std::vector<ReferencePose>& reference, int64_t stamp_ns,
                                                      double max_gap_s);

}  // namespace fleetslam
