#include "core/scan_matching/loop_closure.h"

#include <gtest/gtest.h>

#include <random>

#include "core/scan_matching/testing/synthetic_world.h"

namespace fleetslam {
namespace {

constexpr double kDeg = kPi / 180.0;

class LoopClosureTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    room_ = new testing::SyntheticWorld(testing::RoomWorld());
    const ProbabilityGrid grid = testing::BuildGrid(*room_, 0.1);
    search_grid_ = new ScanMatchGrid(testing::MatchGridOf(grid));
    refinement_grid_ = new ScanMatchGrid(testing::MatchGridOf(grid, 0.2));
  }
  static void TearDownTestSuite() {
    delete refinement_grid_;
    delete search_grid_;
    delete room_;
  }
  static testing::SyntheticWorld* room_;
  static ScanMatchGrid* search_grid_;
  static ScanMatchGrid* refinement_grid_;
};
testing::SyntheticWorld* LoopClosureTest::room_ = nullptr;
ScanMatchGrid* LoopClosureTest::search_grid_ = nullptr;
ScanMatchGrid* LoopClosureTest::refinement_grid_ = nullptr;

TEST_F(LoopClosureTest, FindsAndRefinesATrueClosureAndRejectsAForeignScan) {
  const auto matcher = LoopClosureMatcher::Create(*search_grid_, *refinement_grid_, LoopClosureOptions{});
  ASSERT_TRUE(matcher.ok()) << matcher.status().ToString();
  std::mt19937 rng(81);
  const Rigid2d T_true({25.0, 8.0}, -0.6);
  const ScanPointCloud scan = testing::SampleScan(*room_, T_true, 400, 30.0, {0.05, 0.1}, &rng);
  const Rigid2d guess(T_true.translation() + Eigen::Vector2d(-3.0, 2.0), T_true.yaw_rad() + 12.0 * kDeg);
  const auto closure = (*matcher)->Match(scan, guess);
  ASSERT_TRUE(closure.ok()) << closure.status().ToString();
  ASSERT_TRUE(closure->has_value());
  EXPECT_LT(((*closure)->T_grid_scan.translation() - T_true.translation()).norm(), 0.05);
  EXPECT_LT(std::abs(NormalizeAngle((*closure)->T_grid_scan.yaw_rad() - T_true.yaw_rad())), 0.2 * kDeg);
  EXPECT_GT((*closure)->covariance.determinant(), 0.0);
  EXPECT_EQ((*closure)->loss.kind, RobustLossOptions::Kind::kCauchy);

  const ScanPointCloud foreign =
      testing::SampleScan(testing::CorridorWorld(), Rigid2d(), 400, 30.0, {0.05, 0.0}, &rng);
  const auto none = (*matcher)->Match(foreign, guess);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
}

TEST_F(LoopClosureTest, RejectsAMatchTheRefinementMovesTooFar) {
  LoopClosureOptions o;
  o.max_refinement_translation_m = 0.0;  // any refinement step is too far
  o.max_refinement_rotation_rad = 0.0;
  const auto matcher = LoopClosureMatcher::Create(*search_grid_, *refinement_grid_, o);
  std::mt19937 rng(82);
  const Rigid2d T_true({25.0, 8.0}, -0.6);
  const auto closure = (*matcher)->Match(testing::SampleScan(*room_, T_true, 400, 30.0, {0.05, 0.0}, &rng), T_true);
  ASSERT_TRUE(closure.ok());
  EXPECT_FALSE(closure->has_value());
}

TEST(LoopClosureOptionsTest, InvalidOptionsNameTheNestedField) {
  const ScanMatchGrid grid =
      ScanMatchGrid::FromProbabilities(0.1, {0, 0}, 4, 4, std::vector<float>(16, 0.5f), ScanMatchGridOptions{}).value();
  LoopClosureOptions o;
  o.search.min_score = -1.0;
  auto r = LoopClosureMatcher::Create(grid, grid, o);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("search.min_score"), std::string::npos);
  o = LoopClosureOptions{};
  o.refinement.rotation_weight = -1.0;
  EXPECT_NE(LoopClosureMatcher::Create(grid, grid, o).status().message().find("refinement.rotation_weight"),
            std::string::npos);
  o = LoopClosureOptions{};
  o.loss = RobustLossOptions::Huber(0.0);
  EXPECT_NE(LoopClosureMatcher::Create(grid, grid, o).status().message().find("loss.scale_sigma: "), std::string::npos);
}

// Closures of scans along a drive to one grid: each implies the grid's pose in the world.
std::vector<LoopClosureHypothesis> Drive(const Rigid2d& T_world_grid, int n) {
  std::vector<LoopClosureHypothesis> closures;
  for (int k = 0; k < n; ++k) {
    const Rigid2d T_world_scan({2.0 * k, 0.5 * k}, 0.05 * k);
    closures.push_back({T_world_scan, T_world_grid.inverse() * T_world_scan});
  }
  return closures;
}

TEST(LoopClosureConsistencyTest, KeepsTheLargestAgreeingSetAndDropsTheOutlier) {
  const Rigid2d T_world_grid({-10.0, 4.0}, 0.3);
  std::vector<LoopClosureHypothesis> closures = Drive(T_world_grid, 5);
  closures[2].T_grid_scan = Rigid2d({2.0, 0.0}, 0.0) * closures[2].T_grid_scan;  // a wrong match: 2 m off
  closures[3].T_grid_scan = Rigid2d({0.1, -0.1}, 0.01) * closures[3].T_grid_scan;  // small error: agrees
  const auto kept = ConsistentLoopClosures(closures, LoopClosureConsistencyOptions{});
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(*kept, (std::vector<std::size_t>{0, 1, 3, 4}));
}

TEST(LoopClosureConsistencyTest, ASingleClosureIsNotEnough) {
  const auto kept = ConsistentLoopClosures(Drive(Rigid2d(), 1), LoopClosureConsistencyOptions{});
  ASSERT_TRUE(kept.ok());
  EXPECT_TRUE(kept->empty());
  // Two closures that disagree: neither is kept.
  std::vector<LoopClosureHypothesis> two = Drive(Rigid2d(), 2);
  two[1].T_grid_scan = Rigid2d({0.0, 0.0}, 0.3) * two[1].T_grid_scan;
  EXPECT_TRUE(ConsistentLoopClosures(two, LoopClosureConsistencyOptions{})->empty());
  LoopClosureConsistencyOptions o;
  o.min_consistent = 1;
  EXPECT_EQ(ConsistentLoopClosures(two, o)->size(), 1u);
  o.translation_tolerance_m = -1.0;
  const auto bad = ConsistentLoopClosures(two, o);
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("translation_tolerance_m"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam
