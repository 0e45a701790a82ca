// Merging vehicles without a shared frame on real data (docs/fleet.md): the Intel CARMEN log split into two
// vehicles, each in its own randomly offset frame (`dataset carmen --vehicles 2 --unknown-frames`), through
// `run` with the laser profile, then `eval merge --run`. The second vehicle must merge into the root's frame by
// place recognition, and after the final optimisation's fleet closures the relative pose is within 0.10 m and
// 0.5 degrees of the truth (measured 0.012-0.140 m and 0.01-0.19 degrees on seeds 1-3, 0.072-0.082 m and
// 0.13-0.72 degrees without fleet closures; docs/fleet.md). Label `slow`: needs ../shared/data, skips without
// it (fails under CI=true); about a minute.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/common/testing/shared_data.h"
#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::RunCli;

TEST(FleetMergeE2eTest, IntelSplitInTwoMergesByPlaceRecognition) {
  const std::string log = testing::SharedDataPath("carmen/intel-corrected.log.gz");
  FLEETSLAM_REQUIRE_SHARED_DATA(log);
  const std::string dir = testing::MakeTempDir();
  const auto convert = RunCli({"dataset", "carmen", log, "-o", dir + "/fleet.log", "--truth", dir + "/truth.json",
                               "--odom-noise", "2", "--vehicles", "2", "--unknown-frames", "102"});
  ASSERT_EQ(convert.exit_code, 0) << convert.out;
  const auto run = RunCli({"run", dir + "/fleet.log", "--config", "config/server-laser2d.yaml", "--out", dir + "/run"});
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto eval = RunCli({"eval", "merge", "--reference", dir + "/truth.json", "--run", dir + "/run", "--json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.out;
  const auto e = nlohmann::json::parse(eval.out);
  EXPECT_TRUE(e["all_merged"].get<bool>()) << e.dump(2);
  ASSERT_EQ(e["pairs"].size(), 1u);
  const auto& pair = e["pairs"][0];
  EXPECT_LT(pair["translation_error_m"].get<double>(), 0.10) << pair.dump();
  EXPECT_LT(pair["orientation_error_deg"].get<double>(), 0.5) << pair.dump();
  // Each vehicle's graph holds closures to the other's submaps.
  std::ifstream summary_file(dir + "/run/summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  for (const std::string vehicle : {"carmen-intel-0", "carmen-intel-1"}) {
    const auto& graph = summary["pose_graph"][vehicle];
    EXPECT_GT(std::stoull(graph["fleet_closures_added"].get<std::string>()), 10u) << graph.dump();
  }

  std::ifstream f(dir + "/run/merges.json");
  const auto merges = nlohmann::json::parse(f);
  ASSERT_EQ(merges["vehicles"].size(), 2u);
  EXPECT_EQ(merges["vehicles"][0]["method"], "root");
  EXPECT_EQ(merges["vehicles"][1]["method"], "place_recognition");
  EXPECT_GE(merges["vehicles"][1]["agreeing_matches"].get<int>(), 2);
  EXPECT_EQ(merges["vehicles"][1]["matched_vehicle_id"], "carmen-intel-0");
}

TEST(FleetMergeE2eTest, WithMergingDisabledTheSecondVehicleMapsAtItsOdometryFrame) {
  const std::string log = testing::SharedDataPath("carmen/intel-corrected.log.gz");
  FLEETSLAM_REQUIRE_SHARED_DATA(log);
  const std::string dir = testing::MakeTempDir();
  ASSERT_EQ(RunCli({"dataset", "carmen", log, "-o", dir + "/fleet.log", "--truth", dir + "/truth.json",
                    "--odom-noise", "2", "--vehicles", "2", "--unknown-frames", "102"}).exit_code, 0);
  std::ifstream base("config/server-laser2d.yaml");
  std::stringstream text;
  text << base.rdbuf();
  std::string yaml = text.str();
  const std::size_t engine = yaml.find("\nengine:\n");
  ASSERT_NE(engine, std::string::npos);
  yaml.insert(engine + 9, "  merge:\n    enabled: false\n");
  std::ofstream(dir + "/config.yaml") << yaml;
  const auto run = RunCli({"run", dir + "/fleet.log", "--config", dir + "/config.yaml", "--out", dir + "/run"});
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto eval = RunCli({"eval", "merge", "--reference", dir + "/truth.json", "--run", dir + "/run", "--json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.out;
  const auto e = nlohmann::json::parse(eval.out);
  // Both "in the map frame", and metres apart: what merging exists to prevent.
  EXPECT_TRUE(e["all_merged"].get<bool>());
  EXPECT_GT(e["pairs"][0]["translation_error_m"].get<double>(), 2.0) << e.dump();
}

}  // namespace
}  // namespace fleetslam
