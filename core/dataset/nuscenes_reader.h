// Reader of one nuScenes scene folder (radar only): `samples/RADAR_*/*.pcd` plus the schema tables
// (sample_data, calibrated_sensor, sensor, sample, scene, ego_pose, sample_annotation, instance, category)
// in a `v1.0-*` subfolder.
//
// The result keeps what estimators may see (NuScenesSensorData: the rig and the radar scans) apart from
// the ground truth (NuScenesGroundTruth: ego poses and annotated boxes); ground truth is never fed to an
// estimator, only to evaluations.
// Frames: nuScenes' ego frame (x forward, y left, z up, origin at the rear axle centre) is our vehicle
// frame; its global frame is a local metric map frame (x, y in m). Time stamps are microseconds in the
// tables and nanoseconds here.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/sensor/rig.h"
#include "core/sensor/sensor_data.h"

namespace fleetslam {

struct NuScenesRadarSweep {
  std::string channel;      // "RADAR_FRONT", ...: also the scan's sensor_id and the rig's mount id
  int64_t stamp_ns = 0;
  std::string sample_token;  // the sample (keyframe set) the sweep belongs to
  bool is_key_frame = false;
  std::string filename;      // relative to the scene folder
  RadarScan scan;
};

struct NuScenesSample {
  std::string token;
  int64_t stamp_ns = 0;
  std::vector<int> sweep_indices;  // into NuScenesSensorData::sweeps, time-ordered
};

struct NuScenesSensorData {
  std::string scene_name;
  SensorRig rig;                           // one ARS 408 mount per radar channel, from calibrated_sensor
  std::vector<NuScenesRadarSweep> sweeps;  // time-ordered
  std::vector<NuScenesSample> samples;     // time-ordered
};

struct NuScenesEgoPose {
  int64_t stamp_ns = 0;
  Eigen::Isometry3d T_global_vehicle = Eigen::Isometry3d::Identity();
};

// An annotated 3D box at its sample's time, global frame.
struct NuScenesBox {
  std::string instance_token;
  std::string category;  // e.g. "vehicle.car"
  std::string sample_token;
  int64_t stamp_ns = 0;
  Eigen::Vector3d center_global_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // width, length, height (nuScenes "wlh")
  double yaw_global_rad = 0.0;
  // Centre velocity by finite differences over the instance's neighbouring annotations (the nuScenes
  // devkit's box_velocity: prev and next, or one of them and this one; none when more than 1.5 s apart or
  // the instance has a single annotation).
  std::optional<Eigen::Vector2d> velocity_global_mps;
};

struct NuScenesGroundTruth {
  std::vector<NuScenesEgoPose> ego_poses;        // all poses of the scene's data, time-ordered
  std::vector<NuScenesEgoPose> sweep_ego_poses;  // the pose of each sweep (same index as sensor_data.sweeps)
  std::vector<NuScenesBox> boxes;
  // Datasets that label every detection instead of boxing objects (RadarScenes, read back from a log by
  // NuScenesSceneFromLog): per sweep, one label per detection (empty: unlabelled), and the label that means
  // static (every other is moving). Scored instead of the boxes where present.
  std::vector<std::vector<int32_t>> sweep_detection_labels;  // empty, or one entry per sweep
  int32_t static_label = -1;
  int sweeps_without_pose = 0;  // read back from a log: radar records without a measurement pose, left out
};

struct NuScenesScene {
  NuScenesSensorData sensor_data;
  NuScenesGroundTruth ground_truth;
};

// Ars 408-21 mount of a nuScenes radar channel: extrinsics from calibrated_sensor, the rest from the
// sensor datasheet (72 ms cycle, range rms 0.2 m, azimuth rms 0.5 deg, range-rate rms 0.1 m/s), except the
// gates, which cover what the sensor reports (+-90 deg, 0.2-300 m) rather than the datasheet's +-60 deg and
// 250 m: the sensor reports clusters beyond those, and a mount must admit every detection it is sent.
RadarMount NuScenesRadarMount(const std::string& channel, const Eigen::Vector3d& translation_m,
                              const Eigen::Quaterniond& rotation);

// `scene_dir` holds `samples/` and a `v1.0-*` folder with the tables. `scene_name` selects the scene when
// the tables hold several (empty: the tables must hold exactly one). NOT_FOUND for missing files,
// INVALID_ARGUMENT for malformed content (the message names the file and the row).
StatusOr<NuScenesScene> ReadNuScenesScene(const std::string& scene_dir, const std::string& scene_name = "");

// ReadNuScenesScene's reading of what it has loaded: `tables` maps each table's name ("scene", "sample_data",
// ...) to its JSON text, `read_pcd(filename, channel)` gives the scan of a sample_data row's file. `where`
// names the tables' folder in error messages. Also used by fuzz/nuscenes_tables_fuzzer.cc.
using NuScenesPcdReader = std::function<StatusOr<RadarScan>(const std::string& filename, const std::string& channel)>;
StatusOr<NuScenesScene> ParseNuScenesScene(const std::map<std::string, std::string>& tables,
                                           const NuScenesPcdReader& read_pcd, const std::string& where,
                                           const std::string& scene_name = "");

}  // namespace fleetslam
