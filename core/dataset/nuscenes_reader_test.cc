#include "core/dataset/nuscenes_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>

#include "core/dataset/nuscenes_pcd.h"
#include "core/dataset/testing/nuscenes_fixture.h"

namespace fleetslam {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json Pose(const std::string& token, int64_t t_us, double x) {
  return {{"token", token}, {"timestamp", t_us}, {"rotation", {1, 0, 0, 0}}, {"translation", {x, 0.0, 0.0}}};
}

json Annotation(const std::string& token, const std::string& sample, const std::string& instance, double x,
                const std::string& prev, const std::string& next) {
  return {{"token", token}, {"sample_token", sample}, {"instance_token", instance}, {"translation", {x, 1.0, 0.5}},
          {"size", {1.8, 4.5, 1.5}}, {"rotation", {0.9238795, 0, 0, 0.3826834}}, {"prev", prev}, {"next", next}};
}

fs::path WriteTinyScene() {
  const fs::path dir = testing::FreshTempDir("fleetslam_nuscenes_reader_test");
  const fs::path tables = dir / "v1.0-test";
  auto write = [&](const char* name, const json& j) { testing::WriteFile(tables / (std::string(name) + ".json"), j.dump()); };
  write("scene", json::array({{{"token", "sc"}, {"name", "scene-x"}}}));
  write("sample", json::array({{{"token", "s1"}, {"timestamp", 1000000}, {"scene_token", "sc"}},
                               {{"token", "s2"}, {"timestamp", 1500000}, {"scene_token", "sc"}}}));
  write("sensor", json::array({{{"token", "r"}, {"channel", "RADAR_FRONT"}, {"modality", "radar"}},
                               {{"token", "c"}, {"channel", "CAM_FRONT"}, {"modality", "camera"}}}));
  write("calibrated_sensor",
        json::array({{{"token", "cs1"}, {"sensor_token", "r"}, {"translation", {3.4, 0.0, 0.5}}, {"rotation", {1, 0, 0, 0}}},
                     {{"token", "cs2"}, {"sensor_token", "c"}, {"translation", {1, 0, 1.5}}, {"rotation", {1, 0, 0, 0}}}}));
  auto row = [](const std::string& token, const std::string& sample, const std::string& cs, int64_t t, const std::string& file) {
    return json{{"token", token}, {"sample_token", sample}, {"ego_pose_token", "p" + token}, {"calibrated_sensor_token", cs},
                {"timestamp", t}, {"is_key_frame", true}, {"filename", file}};
  };
  write("sample_data", json::array({row("d2", "s2", "cs1", 1510000, "samples/RADAR_FRONT/b.pcd"),
                                    row("d1", "s1", "cs1", 1010000, "samples/RADAR_FRONT/a.pcd"),
                                    row("d3", "s1", "cs2", 1000000, "samples/CAM_FRONT/x.jpg")}));
  write("ego_pose", json::array({Pose("pd1", 1010000, 1.0), Pose("pd2", 1510000, 4.0), Pose("pd3", 1000000, 0.9),
                                 Pose("far", 99000000, 0.0)}));
  write("category", json::array({{{"token", "k"}, {"name", "vehicle.car"}}}));
  write("instance", json::array({{{"token", "i1"}, {"category_token", "k"}}, {{"token", "i2"}, {"category_token", "k"}}}));
  write("sample_annotation", json::array({Annotation("a1", "s1", "i1", 10.0, "", "a2"), Annotation("a2", "s2", "i1", 12.0, "a1", ""),
                                          Annotation("b1", "s1", "i2", 30.0, "", "")}));
  testing::PcdPoint p;
  p.x = 20.0f;
  p.vx = -5.0f;
  testing::WriteFile(dir / "samples/RADAR_FRONT/a.pcd", testing::MakeRadarPcd({p, p, p}));
  testing::WriteFile(dir / "samples/RADAR_FRONT/b.pcd", testing::MakeRadarPcd({p}));
  return dir;
}

TEST(NuScenesReaderTest, ReadsTinyScene) {
  const fs::path dir = WriteTinyScene();
  const StatusOr<NuScenesScene> scene = ReadNuScenesScene(dir.string());
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  const NuScenesSensorData& data = scene->sensor_data;
  EXPECT_EQ(data.scene_name, "scene-x");
  ASSERT_EQ(data.rig.radars.size(), 1u);  // the camera is not a radar
  const RadarMount& m = data.rig.radars[0];
  EXPECT_EQ(m.sensor_id, "RADAR_FRONT");
  EXPECT_EQ(m.model, RadarModel::kContinentalArs408);
  EXPECT_NEAR(m.T_vehicle_sensor.translation().x(), 3.4, 1e-12);
  ASSERT_EQ(data.sweeps.size(), 2u);
  EXPECT_EQ(data.sweeps[0].stamp_ns, 1010000000);  // time-ordered, microseconds -> nanoseconds
  EXPECT_EQ(data.sweeps[0].scan.detections.size(), 3u);
  EXPECT_EQ(data.sweeps[1].sample_token, "s2");
  ASSERT_EQ(data.samples.size(), 2u);
  EXPECT_EQ(data.samples[0].sweep_indices, std::vector<int>{0});
  const NuScenesGroundTruth& gt = scene->ground_truth;
  EXPECT_EQ(gt.ego_poses.size(), 3u);  // the pose far outside the scene's time span is dropped
  ASSERT_EQ(gt.sweep_ego_poses.size(), 2u);
  EXPECT_NEAR(gt.sweep_ego_poses[1].T_global_vehicle.translation().x(), 4.0, 1e-12);
  ASSERT_EQ(gt.boxes.size(), 3u);
  for (const NuScenesBox& b : gt.boxes) {
    EXPECT_EQ(b.category, "vehicle.car");
    if (b.instance_token == "i1") {
      ASSERT_TRUE(b.velocity_global_mps.has_value());
      EXPECT_NEAR(b.velocity_global_mps->x(), 4.0, 1e-9);  // 2 m in 0.5 s
      EXPECT_NEAR(b.yaw_global_rad, 0.25 * 3.14159265358979, 1e-6);
    } else {
      EXPECT_FALSE(b.velocity_global_mps.has_value());  // single annotation
    }
  }
  EXPECT_EQ(ReadNuScenesScene(dir.string(), "scene-y").status().code(), StatusCode::kNotFound);
  fs::remove(dir / "v1.0-test" / "instance.json");
  EXPECT_EQ(ReadNuScenesScene(dir.string()).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(ReadNuScenesScene((dir / "nope").string()).status().code(), StatusCode::kNotFound);
}

// The tables of a scene folder as ParseNuScenesScene takes them.
std::map<std::string, std::string> TablesOf(const fs::path& tables_dir) {
  std::map<std::string, std::string> tables;
  for (const auto& entry : fs::directory_iterator(tables_dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    tables[entry.path().stem().string()].assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return tables;
}

// Found with fuzz/nuscenes_tables_fuzzer.cc: a timestamp of 1e300 (float to int64) or 9e18 (times 1000) was
// undefined behaviour (UBSan); stamps are integer microseconds in [0, 9e15] now, others refused naming the value.
TEST(NuScenesReaderTest, ParsesTablesInMemoryAndRefusesStampsBeyondInt64Nanoseconds) {
  const fs::path dir = WriteTinyScene();
  const std::map<std::string, std::string> tables = TablesOf(dir / "v1.0-test");
  const NuScenesPcdReader read_pcd = [&dir](const std::string& filename, const std::string& channel) {
    return ReadNuScenesRadarPcd((dir / filename).string(), channel);
  };
  const StatusOr<NuScenesScene> scene = ParseNuScenesScene(tables, read_pcd, "memory");
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  EXPECT_EQ(scene->sensor_data.sweeps.size(), 2u);
  for (const std::string stamp : {"1e300", "9000000000000000000", "18446744073709551615", "-1", "1.5", "\"7\""}) {
    std::map<std::string, std::string> bad = tables;
    const std::size_t at = bad["sample"].find("1000000");
    ASSERT_NE(at, std::string::npos);
    bad["sample"].replace(at, 7, stamp);
    const StatusOr<NuScenesScene> refused = ParseNuScenesScene(bad, read_pcd, "memory");
    EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument) << stamp;
    EXPECT_NE(refused.status().message().find("timestamp"), std::string::npos) << refused.status().message();
  }
  std::map<std::string, std::string> missing = tables;
  missing.erase("category");
  EXPECT_EQ(ParseNuScenesScene(missing, read_pcd, "memory").status().message(),
            "nuScenes table 'memory/category.json' is missing");
  fs::remove_all(dir);
}

TEST(NuScenesReaderTest, ReadsRealScene0523) {
  const std::string path = testing::RealScene0523Path();
  FLEETSLAM_REQUIRE_SHARED_DATA(path);
  const StatusOr<NuScenesScene> scene = ReadNuScenesScene(path);
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  EXPECT_EQ(scene->sensor_data.scene_name, "scene-0523");
  EXPECT_EQ(scene->sensor_data.rig.radars.size(), 5u);
  EXPECT_EQ(scene->sensor_data.sweeps.size(), 200u);
  EXPECT_EQ(scene->sensor_data.samples.size(), 40u);
  size_t points = 0;
  for (const NuScenesRadarSweep& s : scene->sensor_data.sweeps) points += s.scan.detections.size();
  EXPECT_EQ(points, 19277u);
  EXPECT_EQ(scene->ground_truth.ego_poses.size(), 3088u);
  EXPECT_EQ(scene->ground_truth.boxes.size(), 2625u);
}

}  // namespace
}  // namespace fleetslam
