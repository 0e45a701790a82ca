#include "core/scan_matching/correlative_scan_matcher.h"

#include <gtest/gtest.h>

#include <random>

#include "core/scan_matching/testing/synthetic_world.h"

namespace fleetslam {
namespace {

constexpr double kDeg = kPi / 180.0;

class CorrelativeScanMatcherTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    room_ = new testing::SyntheticWorld(testing::RoomWorld());
    room_grid_ = new ScanMatchGrid(testing::MatchGridOf(testing::BuildGrid(*room_, 0.1)));
  }
  static void TearDownTestSuite() {
    delete room_grid_;
    delete room_;
  }
  static testing::SyntheticWorld* room_;
  static ScanMatchGrid* room_grid_;
};
testing::SyntheticWorld* CorrelativeScanMatcherTest::room_ = nullptr;
ScanMatchGrid* CorrelativeScanMatcherTest::room_grid_ = nullptr;

TEST_F(CorrelativeScanMatcherTest, RecoversAKnownOffsetWithNoiseAndOutliers) {
  std::mt19937 rng(11);
  const auto matcher = CorrelativeScanMatcher::Create(*room_grid_, CorrelativeScanMatcherOptions{});
  ASSERT_TRUE(matcher.ok());
  const std::vector<Rigid2d> truths = {Rigid2d({12.3, 9.7}, 0.4), Rigid2d({30.1, 15.2}, -2.0),
                                       Rigid2d({21.0, 6.6}, 3.0)};
  for (const Rigid2d& T_true : truths) {
    const ScanPointCloud scan = testing::SampleScan(*room_, T_true, 300, 25.0, {0.05, 0.1}, &rng);
    // The guess is off by (0.6, -0.45) m and 3 degrees, inside the default 1 m / 5 degree window.
    const Rigid2d guess(T_true.translation() + Eigen::Vector2d(0.6, -0.45), T_true.yaw_rad() + 3.0 * kDeg);
    const auto match = (*matcher)->Match(scan, guess);
    ASSERT_TRUE(match.ok()) << match.status().ToString();
    // Tolerance: one fine cell (0.1 m) in translation plus the noise; one cell at 25 m in yaw (0.23 deg)
    // plus the noise's effect.
    EXPECT_LT((match->T_grid_scan.translation() - T_true.translation()).norm(), 0.12);
    EXPECT_LT(std::abs(NormalizeAngle(match->T_grid_scan.yaw_rad() - T_true.yaw_rad())), 0.4 * kDeg);
    EXPECT_GT(match->score, 0.5);
    // The covariance is positive definite and no wider than the search's resolution would suggest.
    EXPECT_GT(match->covariance.determinant(), 0.0);
    EXPECT_LT(std::sqrt(match->covariance(0, 0)), 0.1);
    EXPECT_LT(std::sqrt(match->covariance(2, 2)), 0.5 * kDeg);
  }
}

TEST_F(CorrelativeScanMatcherTest, OnAMapTheTwoLevelSearchScoresFarFewerCandidates) {
  std::mt19937 rng(13);
  const auto matcher = CorrelativeScanMatcher::Create(*room_grid_, CorrelativeScanMatcherOptions{});
  const Rigid2d T_true({12.3, 9.7}, 0.4);
  const ScanPointCloud scan = testing::SampleScan(*room_, T_true, 200, 25.0, {0.05, 0.1}, &rng);
  const Rigid2d guess(T_true.translation() + Eigen::Vector2d(0.6, -0.45), T_true.yaw_rad() + 3.0 * kDeg);
  const auto fast = (*matcher)->Match(scan, guess);
  const auto full = (*matcher)->MatchExhaustive(scan, guess);
  ASSERT_TRUE(fast.ok() && full.ok());
  EXPECT_EQ(fast->score, full->score);
  EXPECT_EQ(fast->T_grid_scan.translation(), full->T_grid_scan.translation());
  EXPECT_LT(fast->candidates_scored * 5, full->candidates_scored);
}

TEST_F(CorrelativeScanMatcherTest, AGuessOutsideTheWindowIsNotRecovered) {
  // The same scan with a 1.8 m error and a 1 m window: the matcher can only move 1 m.
  std::mt19937 rng(12);
  const auto matcher = CorrelativeScanMatcher::Create(*room_grid_, CorrelativeScanMatcherOptions{});
  const Rigid2d T_true({12.3, 9.7}, 0.4);
  const ScanPointCloud scan = testing::SampleScan(*room_, T_true, 300, 25.0, {0.05, 0.0}, &rng);
  const auto match = (*matcher)->Match(scan, Rigid2d(T_true.translation() + Eigen::Vector2d(1.8, 0.0), 0.4));
  ASSERT_TRUE(match.ok());
  EXPECT_GT((match->T_grid_scan.translation() - T_true.translation()).norm(), 0.7);
}

// Random grids and scans: the two-level search returns exactly the exhaustive search's candidate.
TEST(CorrelativeScanMatcherExactnessTest, TwoLevelSearchEqualsExhaustiveSearch) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 60, h = 50;
    const bool quantised = trial % 3 == 0;  // few distinct values: many exactly tied scores
    std::vector<float> values(static_cast<std::size_t>(w * h));
    for (float& v : values) {
      v = quantised ? static_cast<float>(std::floor(u(rng) * 3.0) / 2.0) : static_cast<float>(u(rng));
    }
    const ScanMatchGrid grid =
        ScanMatchGrid::FromProbabilities(0.1, {0.0, 0.0}, w, h, values, ScanMatchGridOptions{}).value();
    CorrelativeScanMatcherOptions o;
    o.linear_search_window_m = 0.3 + 0.1 * (trial % 5);
    o.angular_search_window_rad = (2.0 + trial % 4) * kDeg;
    o.coarse_resolution_m = 0.2 + 0.1 * (trial % 4);  // 2..5 fine cells
    if (trial % 2 == 1) {
      o.translation_delta_cost_weight = 2.0;
      o.rotation_delta_cost_weight = 50.0;
    }
    const auto matcher = CorrelativeScanMatcher::Create(grid, o);
    ASSERT_TRUE(matcher.ok());
    ScanPointCloud scan;
    for (int i = 0; i < 40; ++i) {
      scan.points_scan_m.push_back({4.0 * u(rng) - 2.0, 4.0 * u(rng) - 2.0});
      if (trial % 4 == 2) scan.weights.push_back(0.1 + u(rng));
    }
    const Rigid2d guess({3.0 + u(rng), 2.5 + u(rng)}, 2.0 * u(rng));
    const auto fast = (*matcher)->Match(scan, guess);
    const auto full = (*matcher)->MatchExhaustive(scan, guess);
    ASSERT_TRUE(fast.ok() && full.ok());
    EXPECT_EQ(fast->score, full->score) << "trial " << trial;
    EXPECT_EQ(fast->T_grid_scan.x_m(), full->T_grid_scan.x_m()) << "trial " << trial;
    EXPECT_EQ(fast->T_grid_scan.y_m(), full->T_grid_scan.y_m()) << "trial " << trial;
    EXPECT_EQ(fast->T_grid_scan.yaw_rad(), full->T_grid_scan.yaw_rad()) << "trial " << trial;
  }
}

// On a plateau every candidate ties: the result must be the exhaustive search's, the guess itself.
TEST(CorrelativeScanMatcherExactnessTest, TiesResolveToTheCandidateNearestTheGuess) {
  const ScanMatchGrid grid = ScanMatchGrid::FromProbabilities(0.1, {-10.0, -10.0}, 200, 200,
                                                              std::vector<float>(200 * 200, 0.7f),
                                                              ScanMatchGridOptions{}).value();
  CorrelativeScanMatcherOptions o;
  o.linear_search_window_m = 1.3;  // blocks from -13 by 5: the one nearest the guess, (2, 2), lacks (0, 0)
  const auto matcher = CorrelativeScanMatcher::Create(grid, o);
  ScanPointCloud scan;
  scan.points_scan_m = {{1.0, 2.0}, {-2.0, 0.5}, {3.0, -1.0}};
  const Rigid2d guess({0.33, -0.21}, 0.1);
  const auto match = (*matcher)->Match(scan, guess);
  ASSERT_TRUE(match.ok());
  EXPECT_EQ(match->T_grid_scan.translation(), guess.translation());
  EXPECT_EQ(match->T_grid_scan.yaw_rad(), guess.yaw_rad());
}

TEST(CorrelativeScanMatcherCorridorTest, CovarianceIsLargerAlongTheCorridorAndThePriorHoldsTheGuess) {
  const testing::SyntheticWorld corridor = testing::CorridorWorld();
  const ScanMatchGrid grid = testing::MatchGridOf(testing::BuildGrid(corridor, 0.1, 30.0));
  std::mt19937 rng(31);
  const Rigid2d T_true({1.0, 0.4}, 0.05);
  const ScanPointCloud scan = testing::SampleScan(corridor, T_true, 300, 20.0, {0.05, 0.0}, &rng);
  CorrelativeScanMatcherOptions o;
  o.translation_delta_cost_weight = 1.0;
  const auto matcher = CorrelativeScanMatcher::Create(grid, o);
  const Rigid2d guess({1.3, 0.1}, 0.05);
  const auto match = (*matcher)->Match(scan, guess);
  ASSERT_TRUE(match.ok());
  EXPECT_NEAR(match->T_grid_scan.y_m(), T_true.y_m(), 0.1);  // across: recovered
  EXPECT_NEAR(match->T_grid_scan.x_m(), guess.x_m(), 0.1);   // along: the prior keeps the guess
  const double sigma_along = std::sqrt(match->covariance(0, 0));
  const double sigma_across = std::sqrt(match->covariance(1, 1));
  EXPECT_GT(sigma_along, 5.0 * sigma_across) << match->covariance;
}

TEST(CorrelativeScanMatcherErrorsTest, BadOptionsAndScansGiveInvalidArgumentNamingTheField) {
  const ScanMatchGrid grid =
      ScanMatchGrid::FromProbabilities(0.1, {0, 0}, 10, 10, std::vector<float>(100, 0.5f), ScanMatchGridOptions{}).value();
  CorrelativeScanMatcherOptions o;
  o.angular_search_window_rad = 4.0;
  auto bad = CorrelativeScanMatcher::Create(grid, o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("angular_search_window_rad"), std::string::npos);
  o = CorrelativeScanMatcherOptions{};
  o.coarse_resolution_m = 0.0;
  EXPECT_NE(CorrelativeScanMatcher::Create(grid, o).status().message().find("coarse_resolution_m"), std::string::npos);
  o = CorrelativeScanMatcherOptions{};
  o.covariance_half_width_cells = 0;
  EXPECT_NE(CorrelativeScanMatcher::Create(grid, o).status().message().find("covariance_half_width_cells"),
            std::string::npos);

  const auto matcher = CorrelativeScanMatcher::Create(grid, CorrelativeScanMatcherOptions{});
  ASSERT_TRUE(matcher.ok());
  auto r = (*matcher)->Match(ScanPointCloud{}, Rigid2d());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("scan.points_scan_m"), std::string::npos);
  ScanPointCloud scan;
  scan.points_scan_m = {{1.0, 0.0}, {NAN, 0.0}};
  EXPECT_NE((*matcher)->Match(scan, Rigid2d()).status().message().find("points_scan_m[1]"), std::string::npos);
  scan.points_scan_m = {{1.0, 0.0}, {2e5, 0.0}};
  EXPECT_NE((*matcher)->Match(scan, Rigid2d()).status().message().find("points_scan_m[1]: farther"), std::string::npos);
  EXPECT_NE((*matcher)->Match(ScanPointCloud{{{1.0, 0.0}}, {}}, Rigid2d({3e7, 0.0}, 0.0)).status().message().find(
                "initial_T_grid_scan: farther"),
            std::string::npos);
  scan.points_scan_m = {{1.0, 0.0}};
  scan.weights = {1.0, 2.0};
  EXPECT_NE((*matcher)->Match(scan, Rigid2d()).status().message().find("scan.weights"), std::string::npos);
  scan.weights = {-1.0};
  EXPECT_NE((*matcher)->Match(scan, Rigid2d()).status().message().find("scan.weights[0]"), std::string::npos);
  scan.weights.clear();
  EXPECT_NE((*matcher)->Match(scan, Rigid2d({INFINITY, 0.0}, 0.0)).status().message().find("initial_T_grid_scan"),
            std::string::npos);
}

}  // namespace
}  // namespace fleetslam
