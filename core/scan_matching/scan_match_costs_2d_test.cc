#include "core/scan_matching/scan_match_costs_2d.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "core/optimization/numeric_jacobian_test_util.h"

namespace fleetslam {
namespace {

ScanMatchGrid SmoothRandomGrid(std::mt19937* rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> values(40 * 40);
  for (float& v : values) v = u(*rng);
  ScanMatchGridOptions o;
  o.smoothing_sigma_m = 0.2;
  return ScanMatchGrid::FromProbabilities(0.1, {-2.0, -2.0}, 40, 40, values, o).value();
}

TEST(OccupiedSpaceCost2dTest, ResidualIsOneMinusTheCellValueAtCellCentres) {
  std::mt19937 rng(51);
  const ScanMatchGrid grid = SmoothRandomGrid(&rng);
  ScanPointCloud scan;
  // Bicubic (Catmull-Rom) interpolation passes through the values at the cell centres.
  scan.points_scan_m = {{0.05, 0.05}, {-1.05, 0.75}, {1.45, -0.35}};
  scan.weights = {1.0, 2.0, 1.0};
  const OccupiedSpaceCost2d cost(grid, scan, 2.0);
  const double pose[3] = {0.0, 0.0, 0.0};
  double r[3];
  ASSERT_TRUE(cost(pose, r));
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector2d& p = scan.points_scan_m[static_cast<std::size_t>(j)];
    const double value = grid.Value(grid.CellX(p.x()), grid.CellY(p.y()));
    const double scale = 2.0 * std::sqrt(scan.weights[static_cast<std::size_t>(j)] / 4.0);
    EXPECT_NEAR(r[j], scale * (1.0 - value), 1e-6) << j;
  }
}

TEST(OccupiedSpaceCost2dTest, AutoDiffJacobianMatchesCentralDifferences) {
  std::mt19937 rng(52);
  const ScanMatchGrid grid = SmoothRandomGrid(&rng);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ScanPointCloud scan;
  for (int i = 0; i < 20; ++i) scan.points_scan_m.push_back({u(rng), u(rng)});
  std::unique_ptr<ceres::CostFunction> cost(OccupiedSpaceCost2d::Create(grid, scan, 1.0));
  for (int trial = 0; trial < 10; ++trial) {
    EXPECT_LT(testing::MaxJacobianError(*cost, {{0.3 * u(rng), 0.3 * u(rng), u(rng)}}, 1e-7), 1e-5) << trial;
  }
}

TEST(DeltaCost2dTest, RegularisersFollowTheirFormulas) {
  const double pose[3] = {1.5, -0.5, kPi - 0.05};
  double r[2];
  TranslationDeltaCost2d(Eigen::Vector2d(1.0, 0.0), 3.0)(pose, r);
  EXPECT_DOUBLE_EQ(r[0], 1.5);
  EXPECT_DOUBLE_EQ(r[1], -1.5);
  double rr;
  RotationDeltaCost2d(-kPi + 0.05, 2.0)(pose, &rr);
  EXPECT_NEAR(rr, 2.0 * -0.1, 1e-12);  // the short way round
  std::unique_ptr<ceres::CostFunction> t(TranslationDeltaCost2d::Create({1.0, 2.0}, 3.0));
  std::unique_ptr<ceres::CostFunction> a(RotationDeltaCost2d::Create(0.3, 2.0));
  EXPECT_LT(testing::MaxJacobianError(*t, {{0.1, 0.2, 0.3}}), 1e-6);
  EXPECT_LT(testing::MaxJacobianError(*a, {{0.1, 0.2, 0.4}}), 1e-6);
}

}  // namespace
}  // namespace fleetslam
