// The published pose-graph benchmarks (ctest label "slow", about 40 s in all): every file reaches the
// certified SE-Sync optimum f* (Rosen et al., IJRR 2019, Tables 1-2) to 0.1 % with the default (chordal)
// start, M3500b reaches from the chordal start the optimum of a good (ground-truth) start, and the ATE
// against the iSAM ground truth stays small.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "core/common/testing/shared_data.h"
#include "core/optimization/g2o_benchmark.h"

namespace fleetslam {
namespace {

// A file of ../shared/data/posegraphs (MANIFEST.md).
std::string PoseGraphFile(const std::string& name) { return testing::SharedDataPath("posegraphs/" + name); }

struct Published {
  const char* file;
  double f_star;
};

void PrintTo(const Published& p, std::ostream* os) { *os << p.file << " f*=" << p.f_star; }

class PublishedOptimumTest : public ::testing::TestWithParam<Published> {};

TEST_P(PublishedOptimumTest, ReachesSeSyncOptimum) {
  const std::string path = PoseGraphFile(GetParam().file);
  FLEETSLAM_REQUIRE_SHARED_DATA(path);
  const StatusOr<G2oBenchmarkReport> report = RunG2oBenchmark(path, {});
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_TRUE(report->converged) << report->solver_summary;
  EXPECT_NEAR(report->sesync_objective / GetParam().f_star, 1.0, 1e-3) << report->sesync_objective;
  RecordProperty("sesync_objective", std::to_string(report->sesync_objective));
  RecordProperty("wall_s", std::to_string(report->wall_s));
}

INSTANTIATE_TEST_SUITE_P(SeSyncTables, PublishedOptimumTest,
                         ::testing::Values(Published{"intel.g2o", 52.35}, Published{"CSAIL.g2o", 31.70},
                                           Published{"manhattan.g2o", 6432.0}, Published{"city10000.g2o", 638.6},
                                           Published{"sphere2500.g2o", 1687.0}, Published{"parking-garage.g2o", 1.263}),
                         [](const auto& test_param) {
                           std::string name = test_param.param.file;
                           return name.substr(0, name.find_first_of(".-"));
                         });

TEST(HardStartTest, M3500bFromChordalReachesTheGoodStartOptimum) {
  const std::string path = PoseGraphFile("M3500b.g2o");
  const std::string truth = PoseGraphFile("groundtruth/manhattanOlson3500_groundtruth.txt");
  FLEETSLAM_REQUIRE_SHARED_DATA(path);
  FLEETSLAM_REQUIRE_SHARED_DATA(truth);
  // Good start: M3500b's edges with the noise-free Manhattan trajectory as vertices.
  StatusOr<PoseGraphData> graph = ReadPoseGraphFile(path);
  StatusOr<PoseGraphData> reference = ReadReferenceTrajectory(truth);
  ASSERT_TRUE(graph.ok() && reference.ok());
  graph->poses_2d = reference->poses_2d;
  const std::string good_start = (std::filesystem::temp_directory_path() / "fleetslam_M3500b_good.g2o").string();
  ASSERT_TRUE(WriteG2oFile(good_start, *graph).ok());
  G2oBenchmarkOptions file_start;
  file_start.initialization = G2oBenchmarkOptions::Initialization::kFile;
  const StatusOr<G2oBenchmarkReport> from_good = RunG2oBenchmark(good_start, file_start);
  std::remove(good_start.c_str());
  G2oBenchmarkOptions chordal;
  chordal.initialization = G2oBenchmarkOptions::Initialization::kChordal;
  const StatusOr<G2oBenchmarkReport> from_chordal = RunG2oBenchmark(path, chordal);
  ASSERT_TRUE(from_good.ok() && from_chordal.ok());
  EXPECT_NEAR(from_chordal->sesync_objective / from_good->sesync_objective, 1.0, 1e-3)
      << from_chordal->sesync_objective << " vs " << from_good->sesync_objective;
  // The file's own start (odometry with 0.2 rad extra noise) ends in a local minimum: recorded, not required.
  const StatusOr<G2oBenchmarkReport> from_file = RunG2oBenchmark(path, file_start);
  ASSERT_TRUE(from_file.ok());
  RecordProperty("sesync_objective_from_file_start", std::to_string(from_file->sesync_objective));
  RecordProperty("sesync_objective_from_chordal", std::to_string(from_chordal->sesync_objective));
}

struct WithTruth {
  const char* file;
  const char* truth;
  double max_ate_m;
};

void PrintTo(const WithTruth& p, std::ostream* os) { *os << p.file << " vs " << p.truth; }

class GroundTruthTest : public ::testing::TestWithParam<WithTruth> {};

TEST_P(GroundTruthTest, AteIsSmall) {
  const std::string path = PoseGraphFile(GetParam().file);
  G2oBenchmarkOptions options;
  options.ground_truth_path = PoseGraphFile(std::string("groundtruth/") + GetParam().truth);
  FLEETSLAM_REQUIRE_SHARED_DATA(path);
  FLEETSLAM_REQUIRE_SHARED_DATA(options.ground_truth_path);
  const StatusOr<G2oBenchmarkReport> report = RunG2oBenchmark(path, options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  ASSERT_TRUE(report->ate.has_value());
  EXPECT_EQ(report->ate->matched_poses, report->poses);
  EXPECT_LT(report->ate->rmse_m, GetParam().max_ate_m);
  RecordProperty("ate_rmse_m", std::to_string(report->ate->rmse_m));
}

INSTANTIATE_TEST_SUITE_P(Isam, GroundTruthTest,
                         ::testing::Values(WithTruth{"manhattan.g2o", "manhattanOlson3500_groundtruth.txt", 1.0},
                                           WithTruth{"manhattanOlson3500.txt", "manhattanOlson3500_groundtruth.txt",
                                                     1.0},
                                           WithTruth{"city10000.g2o", "city10000_groundtruth.txt", 0.1},
                                           WithTruth{"city10000.txt", "city10000_groundtruth.txt", 0.1},
                                           WithTruth{"sphere2500.g2o", "sphere2500_groundtruth.txt", 0.3}),
                         [](const auto& test_param) {
                           std::string name = test_param.param.file;
                           for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

}  // namespace
}  // namespace fleetslam
