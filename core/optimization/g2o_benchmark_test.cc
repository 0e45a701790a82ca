#include "core/optimization/g2o_benchmark.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/common/testing/shared_data.h"
#include "core/optimization/test_graphs_test_util.h"

namespace fleetslam {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(G2oBenchmarkTest, SolvesASmallNoisyGraphAndScoresItAgainstTruth) {
  const PoseGraphData truth = testing::SquareLoops2d(3);
  PoseGraphData noisy = testing::SquareLoops2d(3, 0.05, 0.02, 3);
  noisy.poses_2d.clear();  // edges only: the benchmark chains odometry
  const std::string path = WriteTemp("fleetslam_bench_square.g2o", FormatG2o(noisy));
  const std::string truth_path = WriteTemp("fleetslam_bench_square_truth.g2o", FormatG2o(truth));
  G2oBenchmarkOptions options;
  options.initialization = G2oBenchmarkOptions::Initialization::kFile;  // none in the file: chained odometry
  options.ground_truth_path = truth_path;
  for (const auto objective : {G2oBenchmarkOptions::Objective::kSeSync, G2oBenchmarkOptions::Objective::kChi2}) {
    options.objective = objective;
    const StatusOr<G2oBenchmarkReport> report = RunG2oBenchmark(path, options);
    ASSERT_TRUE(report.ok()) << report.status().ToString();
    EXPECT_EQ(report->poses, 48u);
    EXPECT_EQ(report->edges, noisy.edges_2d.size());
    EXPECT_EQ(report->initialization, "odometry");
    EXPECT_LT(report->chi2_final, report->chi2_initial);
    EXPECT_LT(report->sesync_objective, report->sesync_objective_initial);
    EXPECT_TRUE(report->converged) << report->solver_summary;
    ASSERT_TRUE(report->ate.has_value());
    EXPECT_LT(report->ate->rmse_m, 0.2);
    EXPECT_EQ(report->optimized.poses_2d.size(), 48u);
  }
  std::remove(path.c_str());
  std::remove(truth_path.c_str());
}

TEST(G2oBenchmarkTest, SolvesA3dGraphWithChordalInitialisation) {
  PoseGraphData helix = testing::Helix3d(30);
  helix.poses_3d.clear();
  const std::string path = WriteTemp("fleetslam_bench_helix.g2o", FormatG2o(helix));
  G2oBenchmarkOptions options;
  options.initialization = G2oBenchmarkOptions::Initialization::kChordal;
  const StatusOr<G2oBenchmarkReport> report = RunG2oBenchmark(path, options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->dimension, 3);
  EXPECT_LT(report->sesync_objective, 1e-12);
  std::remove(path.c_str());
}

TEST(G2oBenchmarkTest, BadFilesAreErrorsWithTheLine) {
  const std::string path = WriteTemp("fleetslam_bench_bad.g2o", "VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 oops\n");
  const StatusOr<G2oBenchmarkReport> report = RunG2oBenchmark(path, {});
  ASSERT_FALSE(report.ok());
  EXPECT_NE(report.status().message().find("line 2"), std::string::npos) << report.status().message();
  EXPECT_EQ(RunG2oBenchmark("/nonexistent.g2o", {}).status().code(), StatusCode::kNotFound);
  G2oBenchmarkOptions bad;
  bad.max_iterations = 0;
  EXPECT_EQ(RunG2oBenchmark(path, bad).status().code(), StatusCode::kInvalidArgument);
  std::remove(path.c_str());
}

// The real Intel Research Lab graph (1728 poses, ~0.1 s): the SE-Sync optimum f* = 52.35 (Rosen et al. 2019).
TEST(G2oBenchmarkTest, IntelReachesThePublishedSeSyncOptimum) {
  const std::string path = testing::SharedDataPath("posegraphs/intel.g2o");
  FLEETSLAM_REQUIRE_SHARED_DATA(path);
  const StatusOr<G2oBenchmarkReport> report = RunG2oBenchmark(path, {});
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->poses, 1728u);
  EXPECT_EQ(report->edges, 2512u);
  EXPECT_NEAR(report->sesync_objective, 52.35, 0.001 * 52.35);
}

}  // namespace
}  // namespace fleetslam
