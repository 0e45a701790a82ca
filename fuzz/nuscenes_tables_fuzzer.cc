// The nuScenes JSON table reader (core/dataset/nuscenes_reader.h, `fleetslam dataset nuscenes`): the input is
// the nine tables' JSON texts, separated by NUL bytes, in the order scene, sample, sensor, calibrated_sensor,
// sample_data, ego_pose, sample_annotation, instance, category, then (after a ninth NUL) the bytes of the PCD
// file every sample_data row's filename reads as; ParseNuScenesScene reads them as ReadNuScenesScene reads a
// scene folder. Checks that nothing crashes, hangs or allocates without bound, and for an accepted scene the
// reader's promises: at least one sweep, each sweep in a sample with an ego pose, sweeps and samples in time
// order, unit rotations in the rig and the poses.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "core/dataset/nuscenes_pcd.h"
#include "core/dataset/nuscenes_reader.h"
#include "fuzz/fuzz_check.h"

namespace {

using namespace fleetslam;

constexpr const char* kTables[] = {"scene",    "sample",            "sensor",   "calibrated_sensor", "sample_data",
                                   "ego_pose", "sample_annotation", "instance", "category"};

bool IsRotation(const Eigen::Matrix3d& r) {
  return r.allFinite() && (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::map<std::string, std::string> tables;
  std::size_t pos = 0;
  for (const char* name : kTables) {
    const std::size_t end = input.find('\0', pos);
    if (end == std::string_view::npos) return 0;
    tables[name] = std::string(input.substr(pos, end - pos));
    pos = end + 1;
  }
  const std::string_view pcd = input.substr(pos);
  const NuScenesPcdReader read_pcd = [pcd](const std::string& filename, const std::string& channel) {
    return ParseNuScenesRadarPcd(pcd, channel, filename);
  };
  StatusOr<NuScenesScene> scene = ParseNuScenesScene(tables, read_pcd, "fuzz");
  if (!scene.ok()) return 0;
  const NuScenesSensorData& sensors = scene->sensor_data;
  FUZZ_CHECK(!sensors.sweeps.empty(), "a scene without sweeps");
  FUZZ_CHECK(scene->ground_truth.sweep_ego_poses.size() == sensors.sweeps.size(), "not one ego pose per sweep");
  for (std::size_t k = 1; k < sensors.sweeps.size(); ++k) {
    FUZZ_CHECK(sensors.sweeps[k - 1].stamp_ns <= sensors.sweeps[k].stamp_ns, "sweeps out of time order");
  }
  for (std::size_t k = 1; k < sensors.samples.size(); ++k) {
    FUZZ_CHECK(sensors.samples[k - 1].stamp_ns <= sensors.samples[k].stamp_ns, "samples out of time order");
  }
  for (const NuScenesSample& sample : sensors.samples) {
    for (const int i : sample.sweep_indices) {
      FUZZ_CHECK(i >= 0 && static_cast<std::size_t>(i) < sensors.sweeps.size(), "sweep index out of range");
      FUZZ_CHECK(sensors.sweeps[static_cast<std::size_t>(i)].sample_token == sample.token, "sweep in the wrong sample");
    }
  }
  for (const RadarMount& mount : sensors.rig.radars) {
    FUZZ_CHECK(IsRotation(mount.T_vehicle_sensor.linear()), "mount " + mount.sensor_id + ": not a rotation");
  }
  for (const NuScenesEgoPose& pose : scene->ground_truth.sweep_ego_poses) {
    FUZZ_CHECK(IsRotation(pose.T_global_vehicle.linear()), "ego pose: not a rotation");
  }
  return 0;
}
