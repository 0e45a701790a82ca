#include "core/scan_matching/fast_correlative_scan_matcher.h"

#include <gtest/gtest.h>

#include <random>

#include "core/scan_matching/testing/synthetic_world.h"

namespace fleetslam {
namespace {

using scan_matching_internal::Candidate;

constexpr double kDeg = kPi / 180.0;

// The reference: every fine candidate of the same window scored (internal/correlative_search.h).
Candidate Exhaustive(const ScanMatchGrid& grid, const ScanPointCloud& scan, const Rigid2d& guess,
                     const FastCorrelativeScanMatcherOptions& o) {
  const auto space = scan_matching_internal::MakeSearchSpace(grid.resolution_m(), MaxRange(scan),
                                                             o.linear_search_window_m, o.angular_search_window_rad);
  const auto scans = scan_matching_internal::DiscretizeAllAngles(scan_matching_internal::CellGeometry(grid), scan,
                                                                 guess, space);
  return scan_matching_internal::ExhaustiveSearch(scan_matching_internal::MaxPoolGrid(grid, 1), scans,
                                                  scan_matching_internal::ScanWeights(scan), space, {});
}

TEST(FastCorrelativeScanMatcherTest, BranchAndBoundEqualsExhaustiveSearchOnRandomGrids) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int matched = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 70, h = 60;
    const bool quantised = trial % 3 == 0;  // exact ties between candidates
    std::vector<float> values(static_cast<std::size_t>(w * h));
    for (float& v : values) {
      if (u(rng) < 0.05) {
        v = std::numeric_limits<float>::quiet_NaN();
      } else {
        v = quantised ? static_cast<float>(std::floor(u(rng) * 3.0) / 2.0) : static_cast<float>(u(rng));
      }
    }
    // Smooth half of them so that scores have structure (a clear optimum) as in real maps.
    ScanMatchGridOptions go;
    go.smoothing_sigma_m = (trial % 2 == 0) ? 0.0 : 0.2;
    const ScanMatchGrid grid = ScanMatchGrid::FromProbabilities(0.1, {-3.0, -3.0}, w, h, values, go).value();
    FastCorrelativeScanMatcherOptions o;
    o.linear_search_window_m = 0.4 + 0.3 * (trial % 6);
    o.angular_search_window_rad = (2.0 + 2.0 * (trial % 3)) * kDeg;
    o.branch_and_bound_depth = trial % 7;
    o.min_score = (trial % 5 == 4) ? 0.55 : 0.0;
    const auto matcher = FastCorrelativeScanMatcher::Create(grid, o);
    ASSERT_TRUE(matcher.ok()) << matcher.status().ToString();
    ScanPointCloud scan;
    for (int i = 0; i < 30; ++i) {
      scan.points_scan_m.push_back({4.0 * u(rng) - 2.0, 4.0 * u(rng) - 2.0});
      if (trial % 4 == 1) scan.weights.push_back(0.2 + u(rng));
    }
    const Rigid2d guess({u(rng), u(rng)}, 6.0 * u(rng) - 3.0);
    const auto bnb = (*matcher)->Match(scan, guess);
    ASSERT_TRUE(bnb.ok()) << bnb.status().ToString();
    const Candidate best = Exhaustive(grid, scan, guess, o);
    if (best.score < o.min_score) {
      EXPECT_FALSE(bnb->has_value()) << "trial " << trial;
      continue;
    }
    ASSERT_TRUE(bnb->has_value()) << "trial " << trial;
    ++matched;
    const auto space = scan_matching_internal::MakeSearchSpace(0.1, MaxRange(scan), o.linear_search_window_m,
                                                               o.angular_search_window_rad);
    const Rigid2d expected = scan_matching_internal::CandidatePose(guess, space, best);
    EXPECT_EQ((*bnb)->score, best.score) << "trial " << trial;
    EXPECT_EQ((*bnb)->T_grid_scan.x_m(), expected.x_m()) << "trial " << trial;
    EXPECT_EQ((*bnb)->T_grid_scan.y_m(), expected.y_m()) << "trial " << trial;
    EXPECT_EQ((*bnb)->T_grid_scan.yaw_rad(), expected.yaw_rad()) << "trial " << trial;
  }
  EXPECT_GT(matched, 40);
}

// On a plateau every candidate ties: the result must be the exhaustive search's, the guess itself.
TEST(FastCorrelativeScanMatcherTest, TiesResolveToTheCandidateNearestTheGuess) {
  const ScanMatchGrid grid = ScanMatchGrid::FromProbabilities(0.1, {-10.0, -10.0}, 200, 200,
                                                              std::vector<float>(200 * 200, 0.7f),
                                                              ScanMatchGridOptions{}).value();
  FastCorrelativeScanMatcherOptions o;
  // 21 cells: the top-level node whose corner is nearest the guess, (3, 3), does not hold (0, 0), so the
  // search must explore nodes whose bound equals the best score found.
  o.linear_search_window_m = 2.1;
  o.angular_search_window_rad = 10.0 * kDeg;
  o.branch_and_bound_depth = 3;
  const auto matcher = FastCorrelativeScanMatcher::Create(grid, o);
  ScanPointCloud scan;
  scan.points_scan_m = {{1.0, 2.0}, {-2.0, 0.5}, {3.0, -1.0}};
  const Rigid2d guess({0.33, -0.21}, 0.1);
  const auto match = (*matcher)->Match(scan, guess);
  ASSERT_TRUE(match.ok() && match->has_value());
  EXPECT_FLOAT_EQ(static_cast<float>((*match)->score), 0.7f);
  EXPECT_EQ((*match)->T_grid_scan.translation(), guess.translation());
  EXPECT_EQ((*match)->T_grid_scan.yaw_rad(), guess.yaw_rad());
}

class FastCorrelativeRoomTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    room_ = new testing::SyntheticWorld(testing::RoomWorld());
    grid_ = new ScanMatchGrid(testing::MatchGridOf(testing::BuildGrid(*room_, 0.1)));
  }
  static void TearDownTestSuite() {
    delete grid_;
    delete room_;
  }
  static testing::SyntheticWorld* room_;
  static ScanMatchGrid* grid_;
};
testing::SyntheticWorld* FastCorrelativeRoomTest::room_ = nullptr;
ScanMatchGrid* FastCorrelativeRoomTest::grid_ = nullptr;

TEST_F(FastCorrelativeRoomTest, RecoversALoopClosureSizedOffset) {
  std::mt19937 rng(42);
  const auto matcher = FastCorrelativeScanMatcher::Create(*grid_, FastCorrelativeScanMatcherOptions{});
  ASSERT_TRUE(matcher.ok());
  const Rigid2d T_true({14.0, 11.0}, 1.0);
  const ScanPointCloud scan = testing::SampleScan(*room_, T_true, 400, 30.0, {0.05, 0.1}, &rng);
  // Drift of (4.5, -3.0) m and 20 degrees, inside the default 7 m / 30 degree window.
  const Rigid2d guess(T_true.translation() + Eigen::Vector2d(4.5, -3.0), T_true.yaw_rad() - 20.0 * kDeg);
  const auto match = (*matcher)->Match(scan, guess);
  ASSERT_TRUE(match.ok());
  ASSERT_TRUE(match->has_value());
  EXPECT_LT(((*match)->T_grid_scan.translation() - T_true.translation()).norm(), 0.12);
  EXPECT_LT(std::abs(NormalizeAngle((*match)->T_grid_scan.yaw_rad() - T_true.yaw_rad())), 0.4 * kDeg);
  EXPECT_GT((*match)->score, 0.55);
}

TEST_F(FastCorrelativeRoomTest, MatchFullGridNeedsNoGuess) {
  std::mt19937 rng(43);
  FastCorrelativeScanMatcherOptions o;
  o.min_score = 0.5;
  const auto matcher = FastCorrelativeScanMatcher::Create(*grid_, o);
  const Rigid2d T_true({27.0, 14.0}, -2.5);
  const ScanPointCloud scan = testing::SampleScan(*room_, T_true, 300, 30.0, {0.05, 0.0}, &rng);
  const auto match = (*matcher)->MatchFullGrid(scan);
  ASSERT_TRUE(match.ok());
  ASSERT_TRUE(match->has_value());
  EXPECT_LT(((*match)->T_grid_scan.translation() - T_true.translation()).norm(), 0.12);
  EXPECT_LT(std::abs(NormalizeAngle((*match)->T_grid_scan.yaw_rad() - T_true.yaw_rad())), 0.4 * kDeg);
}

TEST_F(FastCorrelativeRoomTest, NoMatchBelowMinScore) {
  std::mt19937 rng(44);
  // A scan of a different place (the corridor) fits nowhere in the room.
  const ScanPointCloud foreign =
      testing::SampleScan(testing::CorridorWorld(), Rigid2d({0.0, 0.0}, 0.0), 300, 30.0, {0.05, 0.0}, &rng);
  const auto matcher = FastCorrelativeScanMatcher::Create(*grid_, FastCorrelativeScanMatcherOptions{});
  const auto match = (*matcher)->Match(foreign, Rigid2d({20.0, 12.0}, 0.0));
  ASSERT_TRUE(match.ok());
  EXPECT_FALSE(match->has_value());
  // The true scan at the same guess passes the same threshold.
  const ScanPointCloud own = testing::SampleScan(*room_, Rigid2d({20.0, 12.0}, 0.0), 300, 30.0, {0.05, 0.0}, &rng);
  const auto own_match = (*matcher)->Match(own, Rigid2d({20.0, 12.0}, 0.0));
  ASSERT_TRUE(own_match.ok());
  EXPECT_TRUE(own_match->has_value());
}

TEST(FastCorrelativeScanMatcherErrorsTest, BadOptionsAndScansGiveInvalidArgument) {
  const ScanMatchGrid grid =
      ScanMatchGrid::FromProbabilities(0.1, {0, 0}, 4, 4, std::vector<float>(16, 0.5f), ScanMatchGridOptions{}).value();
  FastCorrelativeScanMatcherOptions o;
  o.branch_and_bound_depth = 20;
  auto bad = FastCorrelativeScanMatcher::Create(grid, o);
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("branch_and_bound_depth"), std::string::npos);
  o = FastCorrelativeScanMatcherOptions{};
  o.min_score = 1.5;
  EXPECT_NE(FastCorrelativeScanMatcher::Create(grid, o).status().message().find("min_score"), std::string::npos);
  o = FastCorrelativeScanMatcherOptions{};
  o.linear_search_window_m = -1.0;
  EXPECT_NE(FastCorrelativeScanMatcher::Create(grid, o).status().message().find("linear_search_window_m"),
            std::string::npos);
  const auto matcher = FastCorrelativeScanMatcher::Create(grid, FastCorrelativeScanMatcherOptions{});
  EXPECT_NE((*matcher)->Match(ScanPointCloud{}, Rigid2d()).status().message().find("scan.points_scan_m"),
            std::string::npos);
  EXPECT_NE((*matcher)->MatchFullGrid(ScanPointCloud{}).status().message().find("scan.points_scan_m"),
            std::string::npos);
  ScanPointCloud scan;
  scan.points_scan_m = {{1.0, 1.0}};
  EXPECT_NE((*matcher)->Match(scan, Rigid2d({0.0, NAN}, 0.0)).status().message().find("initial_T_grid_scan"),
            std::string::npos);
}

}  // namespace
}  // namespace fleetslam
