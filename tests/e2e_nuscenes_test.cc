// The real nuScenes extract through the real CLI: `dataset nuscenes` -> `eval doppler`, `replay` into the
// real server, and `run`. Skips when ../shared/data is absent (tests run from the repository root); under
// CI=true the absence fails.
//
// Bounds are set by the physics, not by the figures of one run: ARS 408 range rates have ~0.1 m/s noise and
// a cycle holds hundreds of static detections, so the ego speed is good to a few tenths of a m/s at worst;
// the yaw rate rests on the lever arms of the corner radars (~1 m), so a few deg/s at worst; the ground
// truth itself (finite differences of ego poses) is good to ~0.1 m/s.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/dataset/doppler_eval.h"
#include "core/dataset/nuscenes_reader.h"
#include "core/dataset/testing/nuscenes_fixture.h"
#include "core/io/tum_trajectory.h"
#include "fleetslam/v1/service.pb.h"
#include "tests/message_json.h"
#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::RunCli;

class NuScenesE2eTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string scene = testing::RealScene0523Path();
    if (!std::filesystem::exists(scene)) return;  // SetUp() skips or fails each test
    dir_ = new std::string(testing::MakeTempDir());
    log_ = new std::string(*dir_ + "/scene-0523.log");
    reference_ = new std::string(*dir_ + "/reference.tum");
    const auto convert = RunCli({"dataset", "nuscenes", scene, "-o", *log_, "--reference", *reference_, "--json"});
    ASSERT_EQ(convert.exit_code, 0) << convert.out;
    convert_ = new nlohmann::json(nlohmann::json::parse(convert.out));
  }
  static void TearDownTestSuite() {
    delete convert_;
    delete reference_;
    delete log_;
    delete dir_;
  }
  void SetUp() override {
    FLEETSLAM_REQUIRE_SHARED_DATA(testing::RealScene0523Path());
    ASSERT_NE(convert_, nullptr) << "the conversion failed";
  }

  static nlohmann::json CliJson(const std::vector<std::string>& args) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  }

  static std::string* dir_;
  static std::string* log_;
  static std::string* reference_;
  static nlohmann::json* convert_;
};
std::string* NuScenesE2eTest::dir_ = nullptr;
std::string* NuScenesE2eTest::log_ = nullptr;
std::string* NuScenesE2eTest::reference_ = nullptr;
nlohmann::json* NuScenesE2eTest::convert_ = nullptr;

TEST_F(NuScenesE2eTest, ConvertsEverySweepAndWritesTheReference) {
  const nlohmann::json& s = *convert_;
  EXPECT_EQ(s["vehicle_id"], "nuscenes-scene-0523");
  EXPECT_EQ(s["radars"], 5);
  EXPECT_EQ(s["scans"], 200);  // 40 samples x 5 radars (MANIFEST.md)
  EXPECT_EQ(s["cycles"], 40);
  EXPECT_EQ(s["detections"], 19277);
  EXPECT_EQ(s["records_failing_validation"], 0);
  EXPECT_NEAR(s["duration_s"].get<double>(), 19.5, 0.5);
  std::ifstream in(*reference_);
  std::stringstream text;
  text << in.rdbuf();
  const auto poses = ParseTum(text.str());
  ASSERT_TRUE(poses.ok()) << poses.status().ToString();
  EXPECT_EQ(poses->size(), s["ego_poses"].get<size_t>());
  double path_m = 0.0;
  for (size_t i = 1; i < poses->size(); ++i) {
    path_m += ((*poses)[i].T_world_vehicle.translation() - (*poses)[i - 1].T_world_vehicle.translation()).norm();
  }
  EXPECT_NEAR(path_m, 126.0, 10.0);  // "about 126 m driven" (MANIFEST.md)
}

TEST_F(NuScenesE2eTest, DopplerFiguresArePlausibleAndEqualTheDirectEvaluation) {
  const nlohmann::json j = CliJson({"eval", "doppler", *log_, "--json"});
  for (const char* key : {"speed_rmse_mps", "yaw_rate_rmse_dps", "valid_cycle_fraction", "dynamic_precision",
                          "dynamic_recall"}) {
    ASSERT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GE(j["valid_cycle_fraction"].get<double>(), 0.9);
  EXPECT_LT(j["speed_rmse_mps"].get<double>(), 0.3);
  EXPECT_LT(j["yaw_rate_rmse_dps"].get<double>(), 3.0);
  EXPECT_NEAR(j["distance_radar_m"].get<double>(), j["distance_truth_m"].get<double>(),
              0.03 * j["distance_truth_m"].get<double>());
  for (const char* key : {"dynamic_precision", "dynamic_recall", "doppler_dynamic_precision", "doppler_dynamic_recall"}) {
    EXPECT_GT(j[key].get<double>(), 0.5) << key;
    EXPECT_LE(j[key].get<double>(), 1.0) << key;
  }
  // The log keeps everything the evaluation uses: the same figures as straight from the dataset folder.
  const StatusOr<NuScenesScene> scene = ReadNuScenesScene(testing::RealScene0523Path());
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  const StatusOr<DopplerEvalReport> direct = EvaluateDoppler(*scene, DopplerEvalOptions{});
  ASSERT_TRUE(direct.ok()) << direct.status().ToString();
  EXPECT_EQ(j["num_cycles"], direct->num_cycles);
  EXPECT_EQ(j["num_valid_cycles"], direct->num_valid_cycles);
  EXPECT_NEAR(j["speed_rmse_mps"].get<double>(), direct->speed_rmse_mps, 1e-9);
  EXPECT_NEAR(j["yaw_rate_rmse_dps"].get<double>(), direct->yaw_rate_rmse_dps, 1e-9);
  EXPECT_NEAR(j["dynamic_precision"].get<double>(), direct->clustered_labels.precision(), 1e-12);
  EXPECT_NEAR(j["dynamic_recall"].get<double>(), direct->clustered_labels.recall(), 1e-12);
  EXPECT_EQ(j["labels"]["doppler"]["true_positives"], direct->doppler_labels.true_positives);
  EXPECT_EQ(j["filter_counts"]["input"], direct->filter_counts.input);
}

TEST_F(NuScenesE2eTest, PerRadarCyclesAndARangeOptionRun) {
  const nlohmann::json j = CliJson({"eval", "doppler", *log_, "--json", "--per-radar", "--eval-range", "30"});
  EXPECT_EQ(j["cycle_mode"], "per_radar_scan");
  EXPECT_EQ(j["eval_range_m"], 30.0);
  EXPECT_GT(j["num_cycles"].get<int>(), 150);  // one per sweep, minus those at the ends of the pose track
}

TEST_F(NuScenesE2eTest, TheServerAcceptsAndProcessesEveryMessage) {
  testing::ServerProcess server;
  ASSERT_TRUE(server.ready()) << "fleetslam-server did not start";
  const nlohmann::json replay =
      CliJson({"--server", server.address(), "replay", *log_, "--no-progress", "--finish", "--json"});
  EXPECT_EQ(replay["messages"], 200);
  EXPECT_EQ(replay["sent"], 200);
  EXPECT_EQ(replay["rejected"], 0);
  const auto status =
      testing::ParseMessageJson<v1::GetStatusResponse>(CliJson({"--server", server.address(), "status", "--json"}));
  ASSERT_EQ(status.vehicles_size(), 1);
  EXPECT_EQ(status.vehicles(0).messages_accepted(), 200u);
  EXPECT_EQ(status.vehicles(0).messages_processed(), 200u);
  EXPECT_EQ(status.vehicles(0).messages_rejected(), 0u);
}

TEST_F(NuScenesE2eTest, RunProcessesEveryMessage) {
  const auto r = RunCli({"run", *log_, "--out", *dir_ + "/run", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out << "(an empty map here means the radar-only drive's rays were never released: "
                               "the builder holds them back waiting for GNSS, and run does not finish trajectories)";
  const nlohmann::json run = nlohmann::json::parse(r.out);
  EXPECT_EQ(run["records"], 200);
  EXPECT_EQ(run["rejected"], 0);
}

TEST_F(NuScenesE2eTest, EvalDopplerNeedsGroundTruth) {
  const std::string sim_log = *dir_ + "/sim.log";
  ASSERT_EQ(RunCli({"sim", "--scenario", "demo-loop", "--duration", "1", "-o", sim_log}).exit_code, 0);
  EXPECT_EQ(RunCli({"eval", "doppler", sim_log, "--json"}).exit_code, 1);
}

}  // namespace
}  // namespace fleetslam
