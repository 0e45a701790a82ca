#include "core/dataset/nuscenes_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "core/common/math.h"
#include "core/dataset/nuscenes_pcd.h"

namespace fleetslam {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kMaxBoxVelocityGapS = 1.5;  // the nuScenes devkit's box_velocity(max_time_diff)

// A table value the reader cannot use; caught, with json's own exceptions, as a malformed table.
struct MalformedValue : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Time stamps are integer microseconds in [0, 9 * 10^15] (up to the year 2255): their nanoseconds, and those
// +-1 s (ReadGroundTruth's span), fit int64. A float's conversion or the product beyond int64 would be undefined
// behaviour (found by fuzz/nuscenes_tables_fuzzer.cc).
constexpr int64_t kMaxStampUs = 9'000'000'000'000'000;

int64_t MicrosToNanos(const json& v) {
  const bool in_range = v.is_number_unsigned() ? v.get<uint64_t>() <= static_cast<uint64_t>(kMaxStampUs)
                        : v.is_number_integer() ? v.get<int64_t>() >= 0 && v.get<int64_t>() <= kMaxStampUs
                                                : false;
  if (!in_range) {
    throw MalformedValue("timestamp " + v.dump() + ": not an integer number of microseconds in [0, 9e15]");
  }
  return v.get<int64_t>() * 1000;
}

Eigen::Vector3d Vec3(const json& v) { return Eigen::Vector3d(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()); }

// nuScenes quaternions are [w, x, y, z].
Eigen::Quaterniond Quat(const json& v) {
  return Eigen::Quaterniond(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>(), v.at(3).get<double>())
      .normalized();
}

Eigen::Isometry3d Pose(const json& row) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Quat(row.at("rotation")).toRotationMatrix();
  T.translation() = Vec3(row.at("translation"));
  return T;
}

constexpr const char* kTableNames[] = {"scene",      "sample",   "sensor",           "calibrated_sensor", "sample_data",
                                       "ego_pose",   "sample_annotation", "instance", "category"};

StatusOr<json> ParseTable(const std::string& text, const std::string& label) {
  try {
    json table = json::parse(text);
    if (!table.is_array()) return InvalidArgument(label + ": expected a JSON array");
    return table;
  } catch (const json::exception& e) {
    return InvalidArgument(label + ": " + e.what());
  }
}

StatusOr<fs::path> FindTablesDir(const fs::path& scene_dir) {
  std::error_code ec;
  if (!fs::is_directory(scene_dir, ec)) return NotFound("nuScenes scene folder '" + scene_dir.string() + "' not found");
  std::vector<fs::path> candidates;
  for (const auto& entry : fs::directory_iterator(scene_dir, ec)) {
    if (entry.is_directory() && entry.path().filename().string().rfind("v1.0-", 0) == 0 &&
        fs::exists(entry.path() / "sample_data.json")) {
      candidates.push_back(entry.path());
    }
  }
  if (candidates.size() != 1) {
    return NotFound(scene_dir.string() + ": expected one 'v1.0-*' folder with sample_data.json, found " +
                    std::to_string(candidates.size()));
  }
  return candidates.front();
}

struct Tables {
  json scene, sample, sensor, calibrated_sensor, sample_data, ego_pose, sample_annotation, instance, category;
};

StatusOr<Tables> ParseTables(const std::map<std::string, std::string>& texts, const std::string& where) {
  Tables t;
  json* const tables[] = {&t.scene,    &t.sample,            &t.sensor,   &t.calibrated_sensor, &t.sample_data,
                          &t.ego_pose, &t.sample_annotation, &t.instance, &t.category};
  for (std::size_t k = 0; k < std::size(kTableNames); ++k) {
    const std::string name = kTableNames[k];
    const auto text = texts.find(name);
    if (text == texts.end()) return NotFound("nuScenes table '" + where + "/" + name + ".json' is missing");
    StatusOr<json> parsed = ParseTable(text->second, where + "/" + name + ".json");
    if (!parsed.ok()) return parsed.status();
    *tables[k] = std::move(*parsed);
  }
  return t;
}

double Yaw(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

// Fills the rig, the sweeps and the samples; returns the ego_pose token of each sweep.
Status ReadSensorData(const NuScenesPcdReader& read_pcd, const Tables& t, const std::string& scene_token,
                      NuScenesSensorData* out, std::vector<std::string>* sweep_pose_tokens) {
  std::map<std::string, size_t> sample_index;
  for (const json& row : t.sample) {
    if (row.at("scene_token") != scene_token) continue;
    out->samples.push_back({row.at("token").get<std::string>(), MicrosToNanos(row.at("timestamp")), {}});
  }
  std::sort(out->samples.begin(), out->samples.end(), [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
  for (size_t i = 0; i < out->samples.size(); ++i) sample_index[out->samples[i].token] = i;
  std::unordered_map<std::string, std::pair<std::string, std::string>> sensors;  // token -> channel, modality
  for (const json& row : t.sensor) {
    sensors[row.at("token").get<std::string>()] = {row.at("channel").get<std::string>(), row.at("modality").get<std::string>()};
  }
  std::unordered_map<std::string, const json*> calibrations;
  for (const json& row : t.calibrated_sensor) calibrations[row.at("token").get<std::string>()] = &row;
  struct Row { const json* row; std::string channel; };
  std::vector<Row> rows;
  for (const json& row : t.sample_data) {
    if (!sample_index.count(row.at("sample_token").get<std::string>())) continue;
    const auto cal = calibrations.find(row.at("calibrated_sensor_token").get<std::string>());
    if (cal == calibrations.end()) return InvalidArgument("sample_data " + row.at("token").get<std::string>() + ": unknown calibrated_sensor_token");
    const auto sensor = sensors.find(cal->second->at("sensor_token").get<std::string>());
    if (sensor == sensors.end()) return InvalidArgument("calibrated_sensor " + cal->first + ": unknown sensor_token");
    if (sensor->second.second != "radar") continue;
    const std::string& channel = sensor->second.first;
    if (!out->rig.FindRadar(channel)) {
      out->rig.radars.push_back(NuScenesRadarMount(channel, Vec3(cal->second->at("translation")), Quat(cal->second->at("rotation"))));
    }
    rows.push_back({&row, channel});
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.row->at("timestamp") < b.row->at("timestamp"); });
  for (const Row& r : rows) {
    NuScenesRadarSweep sweep;
    sweep.channel = r.channel;
    sweep.stamp_ns = MicrosToNanos(r.row->at("timestamp"));
    sweep.sample_token = r.row->at("sample_token").get<std::string>();
    sweep.is_key_frame = r.row->value("is_key_frame", false);
    sweep.filename = r.row->at("filename").get<std::string>();
    StatusOr<RadarScan> scan = read_pcd(sweep.filename, r.channel);
    if (!scan.ok()) return scan.status();
    sweep.scan = std::move(*scan);
    out->samples[sample_index.at(sweep.sample_token)].sweep_indices.push_back(static_cast<int>(out->sweeps.size()));
    out->sweeps.push_back(std::move(sweep));
    sweep_pose_tokens->push_back(r.row->at("ego_pose_token").get<std::string>());
  }
  if (out->sweeps.empty()) return InvalidArgument("scene " + out->scene_name + ": no radar sample_data rows");
  return Status::Ok();
}

Status ReadGroundTruth(const Tables& t, const NuScenesSensorData& sensors, const std::vector<std::string>& pose_tokens,
                       NuScenesGroundTruth* out) {
  // Ego poses within the scene's time span (+- 1 s), and the pose of every sweep.
  const int64_t t_min = std::min(sensors.sweeps.front().stamp_ns, sensors.samples.front().stamp_ns) - 1'000'000'000;
  const int64_t t_max = std::max(sensors.sweeps.back().stamp_ns, sensors.samples.back().stamp_ns) + 1'000'000'000;
  std::unordered_map<std::string, NuScenesEgoPose> by_token;
  for (const json& row : t.ego_pose) {
    const NuScenesEgoPose pose{MicrosToNanos(row.at("timestamp")), Pose(row)};
    by_token[row.at("token").get<std::string>()] = pose;
    if (pose.stamp_ns >= t_min && pose.stamp_ns <= t_max) out->ego_poses.push_back(pose);
  }
  std::sort(out->ego_poses.begin(), out->ego_poses.end(), [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
  for (const std::string& token : pose_tokens) {
    const auto it = by_token.find(token);
    if (it == by_token.end()) return InvalidArgument("ego_pose " + token + ": referenced by sample_data but missing");
    out->sweep_ego_poses.push_back(it->second);
  }
  // Boxes of the scene's samples, with the category of their instance.
  std::unordered_map<std::string, std::string> category_name, instance_category;
  for (const json& row : t.category) category_name[row.at("token").get<std::string>()] = row.at("name").get<std::string>();
  for (const json& row : t.instance) {
    instance_category[row.at("token").get<std::string>()] = category_name[row.at("category_token").get<std::string>()];
  }
  std::unordered_map<std::string, int64_t> sample_stamp;
  for (const NuScenesSample& s : sensors.samples) sample_stamp[s.token] = s.stamp_ns;
  std::unordered_map<std::string, const json*> annotation;
  for (const json& row : t.sample_annotation) annotation[row.at("token").get<std::string>()] = &row;
  auto stamp_of = [&](const json& row) -> std::optional<int64_t> {
    const auto s = sample_stamp.find(row.at("sample_token").get<std::string>());
    if (s == sample_stamp.end()) return std::nullopt;  // a neighbour outside this scene's samples
    return s->second;
  };
  for (const json& row : t.sample_annotation) {
    const std::optional<int64_t> stamp = stamp_of(row);
    if (!stamp) continue;
    NuScenesBox box;
    box.instance_token = row.at("instance_token").get<std::string>();
    box.category = instance_category[box.instance_token];
    box.sample_token = row.at("sample_token").get<std::string>();
    box.stamp_ns = *stamp;
    box.center_global_m = Vec3(row.at("translation"));
    box.size_m = Vec3(row.at("size"));
    box.yaw_global_rad = Yaw(Quat(row.at("rotation")));
    // Velocity as the devkit computes it: neighbours' centres over their time difference.
    const json* prev = row.value("prev", "").empty() ? nullptr : annotation[row.at("prev").get<std::string>()];
    const json* next = row.value("next", "").empty() ? nullptr : annotation[row.at("next").get<std::string>()];
    const json* first = prev ? prev : &row;
    const json* last = next ? next : &row;
    const std::optional<int64_t> t0 = stamp_of(*first), t1 = stamp_of(*last);
    if (first != last && t0 && t1) {
      const double dt_s = static_cast<double>(*t1 - *t0) * 1e-9;
      const double max_gap_s = (prev && next ? 2.0 : 1.0) * kMaxBoxVelocityGapS;
      if (dt_s > 0.0 && dt_s <= max_gap_s) {
        box.velocity_global_mps = (Vec3(last->at("translation")) - Vec3(first->at("translation"))).head<2>() / dt_s;
      }
    }
    out->boxes.push_back(std::move(box));
  }
  return Status::Ok();
}

}  // namespace

RadarMount NuScenesRadarMount(const std::string& channel, const Eigen::Vector3d& translation_m,
                              const Eigen::Quaterniond& rotation) {
  RadarMount m;
  m.sensor_id = channel;
  m.model = RadarModel::kContinentalArs408;
  m.T_vehicle_sensor = Eigen::Isometry3d::Identity();
  m.T_vehicle_sensor.linear() = rotation.normalized().toRotationMatrix();
  m.T_vehicle_sensor.translation() = translation_m;
  // What the sensor reports, not the datasheet's coverage (near range +-60 deg, far range 250 m): the
  // ARS 408 also reports clusters beyond both (scene-0523: 459 of 19277 beyond +-60 deg, up to 86 deg; 34
  // beyond 250 m, up to 258 m), and the API rejects a whole scan for one detection outside the mount. Most of
  // them carry an ambiguous Doppler state and are filtered by the front end's cluster-state rules anyway.
  m.azimuth_fov_rad = kPi;  // the front half-plane
  m.min_range_m = 0.2;
  m.max_range_m = 300.0;
  m.cycle_time_s = 0.072;
  m.range_rms_m = 0.2;
  m.azimuth_rms_rad = 0.5 * kPi / 180.0;
  m.range_rate_rms_mps = 0.1;
  return m;
}

StatusOr<NuScenesScene> ParseNuScenesScene(const std::map<std::string, std::string>& tables,
                                           const NuScenesPcdReader& read_pcd, const std::string& where,
                                           const std::string& scene_name) {
  StatusOr<Tables> parsed = ParseTables(tables, where);
  if (!parsed.ok()) return parsed.status();
  NuScenesScene scene;
  try {
    std::string scene_token;
    for (const json& row : parsed->scene) {
      if (!scene_name.empty() && row.at("name") != scene_name) continue;
      if (!scene_token.empty()) return InvalidArgument(where + "/scene.json: several scenes; name one");
      scene_token = row.at("token").get<std::string>();
      scene.sensor_data.scene_name = row.at("name").get<std::string>();
    }
    if (scene_token.empty()) return NotFound(where + "/scene.json: scene '" + scene_name + "' not found");
    std::vector<std::string> pose_tokens;
    FLEETSLAM_RETURN_IF_ERROR(ReadSensorData(read_pcd, *parsed, scene_token, &scene.sensor_data, &pose_tokens));
    FLEETSLAM_RETURN_IF_ERROR(ReadGroundTruth(*parsed, scene.sensor_data, pose_tokens, &scene.ground_truth));
  } catch (const json::exception& e) {
    return InvalidArgument(where + ": malformed table: " + e.what());
  } catch (const MalformedValue& e) {
    return InvalidArgument(where + ": malformed table: " + e.what());
  }
  return scene;
}

StatusOr<NuScenesScene> ReadNuScenesScene(const std::string& scene_dir, const std::string& scene_name) {
  const StatusOr<fs::path> dir = FindTablesDir(scene_dir);
  if (!dir.ok()) return dir.status();
  std::map<std::string, std::string> tables;
  for (const char* name : kTableNames) {
    const fs::path path = *dir / (std::string(name) + ".json");
    std::ifstream in(path, std::ios::binary);
    if (!in) return NotFound("nuScenes table '" + path.string() + "' cannot be opened");
    tables[name].assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const NuScenesPcdReader read_pcd = [&scene_dir](const std::string& filename, const std::string& channel) {
    return ReadNuScenesRadarPcd((fs::path(scene_dir) / filename).string(), channel);
  };
  return ParseNuScenesScene(tables, read_pcd, dir->string(), scene_name);
}

}  // namespace fleetslam
