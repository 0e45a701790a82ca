// Issue 6's road-boundary targets end to end, through the commands a user runs (docs/road-boundaries.md):
// `fleetslam sim`, `fleetslam run`, `fleetslam eval boundaries --json`. One seed per scenario. The
// thresholds are the targets, not the measured figures (F 0.972 / 0.981, detection rate 99.5 % /
// 99.9 % on these seeds).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/server_process.h"

namespace fleetslam {
namespace {

using testing::RunCli;

nlohmann::json SimulateRunAndScore(const std::string& scenario) {
  const std::string dir = testing::MakeTempDir();
  const std::string log = dir + "/drive.log", truth = dir + "/truth.json", out = dir + "/run";
  const auto sim = RunCli({"sim", "--scenario", scenario, "--seed", "1", "-o", log, "--truth", truth});
  EXPECT_EQ(sim.exit_code, 0) << sim.out;
  const auto run = RunCli({"run", log, "--out", out});
  EXPECT_EQ(run.exit_code, 0) << run.out;
  const auto eval = RunCli({"eval", "boundaries", "--reference", truth, "--run", out, "--json"});
  EXPECT_EQ(eval.exit_code, 0) << eval.out;
  return nlohmann::json::parse(eval.out);
}

TEST(BoundaryEvalE2eTest, RuralBendsMeetsTheTargets) {
  const auto j = SimulateRunAndScore("rural-bends");
  EXPECT_GT(j.at("f_score").get<double>(), 0.85) << j.dump();
  EXPECT_GT(j.at("detection_rate").get<double>(), 0.98) << j.dump();
  // Both sides along the whole window: no region around the vehicle falls behind.
  for (const auto& r : j.at("regions")) EXPECT_GT(r.at("recall").get<double>(), 0.85) << r.dump();
}

TEST(BoundaryEvalE2eTest, HighwayMeetsTheTargets) {
  const auto j = SimulateRunAndScore("highway");
  EXPECT_GT(j.at("f_score").get<double>(), 0.90) << j.dump();
  EXPECT_GT(j.at("detection_rate").get<double>(), 0.98) << j.dump();
}

}  // namespace
}  // namespace fleetslam
