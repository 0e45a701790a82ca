#include "core/scan_matching/ceres_scan_matcher.h"

#include <gtest/gtest.h>

#include <random>

#include "core/scan_matching/testing/synthetic_world.h"

namespace fleetslam {
namespace {

constexpr double kDeg = kPi / 180.0;
constexpr double kSmoothingSigmaM = 0.2;

class CeresScanMatcherTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    room_ = new testing::SyntheticWorld(testing::RoomWorld());
    grid_ = new ScanMatchGrid(testing::MatchGridOf(testing::BuildGrid(*room_, 0.1), kSmoothingSigmaM));
  }
  static void TearDownTestSuite() {
    delete grid_;
    delete room_;
  }
  static testing::SyntheticWorld* room_;
  static ScanMatchGrid* grid_;
};
testing::SyntheticWorld* CeresScanMatcherTest::room_ = nullptr;
ScanMatchGrid* CeresScanMatcherTest::grid_ = nullptr;

TEST_F(CeresScanMatcherTest, RecoversAKnownOffsetBelowTheCellSize) {
  std::mt19937 rng(61);
  CeresScanMatcherOptions o;
  const auto matcher = CeresScanMatcher::Create(o);
  ASSERT_TRUE(matcher.ok());
  for (const Rigid2d& T_true : {Rigid2d({12.3, 9.7}, 0.4), Rigid2d({30.1, 15.2}, -2.0)}) {
    const ScanPointCloud scan = testing::SampleScan(*room_, T_true, 500, 25.0, {0.05, 0.05}, &rng);
    // Off by (0.25, -0.2) m and 1.5 degrees: about the error the correlative matcher leaves, times three.
    const Rigid2d guess(T_true.translation() + Eigen::Vector2d(0.25, -0.2), T_true.yaw_rad() + 1.5 * kDeg);
    const auto match = (*matcher)->Match(*grid_, scan, guess);
    ASSERT_TRUE(match.ok()) << match.status().ToString();
    // Sub-cell accuracy: 0.1 m cells, 0.05 m point noise averaged over 500 points.
    EXPECT_LT((match->T_grid_scan.translation() - T_true.translation()).norm(), 0.04) << match->T_grid_scan.x_m();
    EXPECT_LT(std::abs(NormalizeAngle(match->T_grid_scan.yaw_rad() - T_true.yaw_rad())), 0.15 * kDeg);
    EXPECT_LT(match->final_cost, match->initial_cost);
    EXPECT_GT(match->mean_probability, 0.0);
    EXPECT_GT(match->covariance.determinant(), 0.0);
  }
}

TEST_F(CeresScanMatcherTest, CovarianceShrinksWithMorePoints) {
  for (const auto method : {CeresScanMatcherOptions::Covariance::kGaussNewton,
                            CeresScanMatcherOptions::Covariance::kSandwich}) {
    std::mt19937 rng(62);
    CeresScanMatcherOptions o;
    o.covariance = method;
    o.map_stddev_m = 0.0;  // the scan's part alone: the map's error does not average away
    o.map_stddev_rad = 0.0;
    const auto matcher = CeresScanMatcher::Create(o);
    const Rigid2d T_true({20.0, 12.0}, 0.7);
    const auto few =
        (*matcher)->Match(*grid_, testing::SampleScan(*room_, T_true, 100, 25.0, {0.05, 0.0}, &rng), T_true);
    const auto many =
        (*matcher)->Match(*grid_, testing::SampleScan(*room_, T_true, 1000, 25.0, {0.05, 0.0}, &rng), T_true);
    ASSERT_TRUE(few.ok() && many.ok());
    // Same geometry, ten times the points: about a tenth of the variance in every direction.
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(many->covariance(k, k), 0.3 * few->covariance(k, k)) << k;
      EXPECT_GT(many->covariance(k, k), 0.03 * few->covariance(k, k)) << k;
    }
  }
}

// Over many scans with known noise: the sandwich covariance matches the errors, the Gauss-Newton one is
// conservative (wider). Mean squared Mahalanobis error: 3 for a calibrated covariance.
TEST_F(CeresScanMatcherTest, CovarianceCalibrationOnSyntheticScans) {
  for (const auto method : {CeresScanMatcherOptions::Covariance::kGaussNewton,
                            CeresScanMatcherOptions::Covariance::kSandwich}) {
    std::mt19937 rng(65);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    CeresScanMatcherOptions o;
    o.covariance = method;
    const auto matcher = CeresScanMatcher::Create(o);
    double chi2 = 0.0;
    const int kTrials = 30;
    for (int t = 0; t < kTrials; ++t) {
      const Rigid2d T_true({8.0 + 24.0 * u(rng), 5.0 + 14.0 * u(rng)}, 6.0 * u(rng) - 3.0);
      const ScanPointCloud scan = testing::SampleScan(*room_, T_true, 200, 25.0, {0.1, 0.0}, &rng);
      const Rigid2d guess(T_true.translation() + Eigen::Vector2d(0.1 * u(rng) - 0.05, 0.1 * u(rng) - 0.05),
                          T_true.yaw_rad() + 0.2 * kDeg * (u(rng) - 0.5));
      const auto match = (*matcher)->Match(*grid_, scan, guess);
      ASSERT_TRUE(match.ok());
      const Eigen::Vector3d e(match->T_grid_scan.x_m() - T_true.x_m(), match->T_grid_scan.y_m() - T_true.y_m(),
                              NormalizeAngle(match->T_grid_scan.yaw_rad() - T_true.yaw_rad()));
      chi2 += e.dot(match->covariance.inverse() * e) / kTrials;
    }
    if (method == CeresScanMatcherOptions::Covariance::kGaussNewton) {
      EXPECT_LT(chi2, 1.5);
    } else {
      EXPECT_GT(chi2, 1.0);
      EXPECT_LT(chi2, 9.0);
    }
  }
}

TEST_F(CeresScanMatcherTest, LargeRegularisationKeepsTheGuess) {
  std::mt19937 rng(63);
  CeresScanMatcherOptions o;
  o.translation_weight = 1e4;
  o.rotation_weight = 1e4;
  const auto matcher = CeresScanMatcher::Create(o);
  const Rigid2d T_true({12.3, 9.7}, 0.4);
  const Rigid2d guess(T_true.translation() + Eigen::Vector2d(0.25, -0.2), T_true.yaw_rad() + 1.5 * kDeg);
  const auto match =
      (*matcher)->Match(*grid_, testing::SampleScan(*room_, T_true, 300, 25.0, {0.05, 0.0}, &rng), guess);
  ASSERT_TRUE(match.ok());
  EXPECT_LT((match->T_grid_scan.translation() - guess.translation()).norm(), 1e-3);
}

TEST(CeresScanMatcherCorridorTest, CovarianceIsLargerAlongTheCorridorThanAcross) {
  const testing::SyntheticWorld corridor = testing::CorridorWorld();
  const ScanMatchGrid grid = testing::MatchGridOf(testing::BuildGrid(corridor, 0.1, 30.0), kSmoothingSigmaM);
  for (const auto method : {CeresScanMatcherOptions::Covariance::kGaussNewton,
                            CeresScanMatcherOptions::Covariance::kSandwich}) {
    std::mt19937 rng(64);
    const Rigid2d T_true({1.0, 0.4}, 0.05);
    const ScanPointCloud scan = testing::SampleScan(corridor, T_true, 500, 20.0, {0.05, 0.0}, &rng);
    CeresScanMatcherOptions o;
    o.covariance = method;
    const auto matcher = CeresScanMatcher::Create(o);
    const auto match = (*matcher)->Match(grid, scan, Rigid2d({1.1, 0.5}, 0.06));
    ASSERT_TRUE(match.ok());
    EXPECT_NEAR(match->T_grid_scan.y_m(), T_true.y_m(), 0.03);
    const double sigma_along = std::sqrt(match->covariance(0, 0));
    const double sigma_across = std::sqrt(match->covariance(1, 1));
    EXPECT_GT(sigma_along, 10.0 * sigma_across) << match->covariance;
    EXPECT_GT(sigma_along, 0.1) << static_cast<int>(method) << "\n" << match->covariance;  // > a cell
    EXPECT_LE(sigma_along, o.max_stddev_m);             // bounded by the floor
    EXPECT_GT(match->covariance.determinant(), 0.0);
  }
}

TEST(CeresScanMatcherErrorsTest, BadOptionsAndScansGiveInvalidArgumentNamingTheField) {
  CeresScanMatcherOptions o;
  o.occupied_space_weight = 0.0;
  auto bad = CeresScanMatcher::Create(o);
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("occupied_space_weight"), std::string::npos);
  o = CeresScanMatcherOptions{};
  o.translation_weight = -1.0;
  EXPECT_NE(CeresScanMatcher::Create(o).status().message().find("translation_weight"), std::string::npos);
  o = CeresScanMatcherOptions{};
  o.max_num_iterations = 0;
  EXPECT_NE(CeresScanMatcher::Create(o).status().message().find("max_num_iterations"), std::string::npos);
  o = CeresScanMatcherOptions{};
  o.max_stddev_rad = NAN;
  EXPECT_NE(CeresScanMatcher::Create(o).status().message().find("max_stddev_rad"), std::string::npos);

  const ScanMatchGrid grid =
      ScanMatchGrid::FromProbabilities(0.1, {0, 0}, 4, 4, std::vector<float>(16, 0.5f), ScanMatchGridOptions{}).value();
  const auto matcher = CeresScanMatcher::Create(CeresScanMatcherOptions{});
  const auto r = (*matcher)->Match(grid, ScanPointCloud{}, Rigid2d());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("scan.points_scan_m"), std::string::npos);
  ScanPointCloud scan;
  scan.points_scan_m = {{0.1, 0.1}};
  EXPECT_NE((*matcher)->Match(grid, scan, Rigid2d({0.0, 0.0}, NAN)).status().message().find("initial_T_grid_scan"),
            std::string::npos);
}

}  // namespace
}  // namespace fleetslam
