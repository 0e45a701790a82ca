// Whole radar drives (../shared/data: nuscenes-radar-sweeps, radarscenes/105) through `dataset`, `run` with
// the default configuration and `eval trajectory` against the dataset's reference, holding the figures of
// docs/radar-frontend.md ("Whole drives") with some margin. RadarScenes with the car's odometry: KITTI
// segment drift below 0.6 % (measured 0.41 %: the Doppler yaw rate kept out beside the gyro on its
// front-corner rig); radar only it is recorded as missing its target (26.6 %), and held below 30 % so that a
// change that makes it worse is seen. nuScenes scene-0655 with its CAN inputs: ATE below 0.25 m (measured
// 0.18 m). Label `slow`: needs ../shared/data, skips without it (fails under CI=true); about two minutes.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/testing/shared_data.h"
#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::RunCli;

// `dataset FORMAT DIR` (radar only when asked), `run`, `eval trajectory`: the evaluation's JSON.
nlohmann::json RunDrive(const std::string& format, const std::string& dir, const std::string& vehicle_id,
                        bool radar_only) {
  const std::string work = testing::MakeTempDir();
  std::vector<std::string> convert_args = {
      "dataset", format, dir, "-o", work + "/drive.log", "--reference", work + "/reference.tum"};
  if (radar_only) convert_args.push_back("--radar-only");
  const auto convert = RunCli(convert_args);
  EXPECT_EQ(convert.exit_code, 0) << convert.out;
  const auto run = RunCli({"run", work + "/drive.log", "--out", work + "/run"});
  EXPECT_EQ(run.exit_code, 0) << run.out;
  const auto eval = RunCli({"eval", "trajectory", "--reference", work + "/reference.tum", "--estimate",
                            work + "/run/trajectory_" + vehicle_id + ".tum", "--json"});
  EXPECT_EQ(eval.exit_code, 0) << eval.out;
  return nlohmann::json::parse(eval.out);
}

TEST(RadarDrivesE2eTest, RadarScenesWithTheCarsOdometryHoldsItsHeading) {
  const std::string dir = testing::SharedDataPath("radarscenes/105");
  FLEETSLAM_REQUIRE_SHARED_DATA(dir);
  const auto e = RunDrive("radarscenes", dir, "radarscenes-105", false);
  EXPECT_GT(e["reference_length_m"].get<double>(), 2100.0);
  EXPECT_LT(e["segment_drift_pct"].get<double>(), 0.6) << e.dump();
  EXPECT_LT(e["ate_rmse_m"].get<double>(), 6.0) << e.dump();
}

TEST(RadarDrivesE2eTest, RadarScenesRadarOnlyIsNoWorseThanRecorded) {
  const std::string dir = testing::SharedDataPath("radarscenes/105");
  FLEETSLAM_REQUIRE_SHARED_DATA(dir);
  const auto e = RunDrive("radarscenes", dir, "radarscenes-105", true);
  EXPECT_LT(e["segment_drift_pct"].get<double>(), 30.0) << e.dump();
}

// eval doppler scores the front end against RadarScenes' own per-detection labels (docs/radar-frontend.md:
// recall 0.96, precision 0.21 clustered within 50 m; yaw-rate RMSE 1.91 deg/s), and writes every scored
// detection with --detections-csv.
TEST(RadarDrivesE2eTest, RadarScenesDopplerAgainstItsLabels) {
  const std::string dir = testing::SharedDataPath("radarscenes/105");
  FLEETSLAM_REQUIRE_SHARED_DATA(dir);
  const std::string work = testing::MakeTempDir();
  const auto convert = RunCli({"dataset", "radarscenes", dir, "-o", work + "/drive.log", "--radar-only"});
  ASSERT_EQ(convert.exit_code, 0) << convert.out;
  const auto eval =
      RunCli({"eval", "doppler", work + "/drive.log", "--json", "--detections-csv", work + "/detections.csv"});
  ASSERT_EQ(eval.exit_code, 0) << eval.out;
  const auto e = nlohmann::json::parse(eval.out);
  EXPECT_EQ(e["cycle_mode"], "engine_cycles");
  EXPECT_GT(e["dynamic_recall"].get<double>(), 0.9) << e.dump();
  EXPECT_GT(e["dynamic_precision"].get<double>(), 0.15) << e.dump();
  EXPECT_LT(e["yaw_rate_rmse_dps"].get<double>(), 2.1) << e.dump();
  std::ifstream csv(work + "/detections.csv");
  std::string line;
  size_t rows = 0, moving = 0;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("cycle,sweep,detection,sensor_id,range_m,truly_moving", 0), 0u) << line;
  while (std::getline(csv, line)) {
    ++rows;
    std::istringstream fields(line);
    std::string field;
    for (int column = 0; column <= 5; ++column) std::getline(fields, field, ',');  // column 5: truly_moving
    moving += field == "1";
  }
  EXPECT_GT(rows, 1'000'000u);
  EXPECT_NEAR(static_cast<double>(moving), 22061.0, 500.0);
}

TEST(RadarDrivesE2eTest, NuScenesSweepsWithCanInputs) {
  const std::string dir = testing::SharedDataPath("nuscenes-radar-sweeps/scene-0655");
  FLEETSLAM_REQUIRE_SHARED_DATA(dir);
  const auto e = RunDrive("nuscenes-sweeps", dir, "nuscenes-sweeps-scene-0655", false);
  EXPECT_LT(e["ate_rmse_m"].get<double>(), 0.25) << e.dump();
}

}  // namespace
}  // namespace fleetslam
