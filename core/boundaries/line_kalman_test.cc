#include "core/boundaries/line_kalman.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

TEST(LineKalmanTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<LineKalmanOptions>({
      FLEETSLAM_SPOIL(initial_sigma_a, 0.0),
      FLEETSLAM_SPOIL(initial_sigma_b, -0.5),
      FLEETSLAM_SPOIL(walk_sigma_a_per_sqrt_m, -0.002),
      FLEETSLAM_SPOIL(walk_sigma_b_per_sqrt_m, std::nan("")),
      FLEETSLAM_SPOIL(slope_reversion_m, -1.0),
  });
}

TEST(LineKalmanTest, ConvergesToTheLineThroughNoisyPoints) {
  LineKalman kf(LineKalmanOptions{}, 0.0, 3.0);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (int frame = 0; frame < 20; ++frame) {
    kf.Predict(1.0);
    std::vector<Eigen::Vector2d> points;
    for (double s = -20.0; s <= 20.0; s += 2.0) points.emplace_back(s, 0.02 * s + 4.0 + noise(rng));
    kf.Update(points, 0.2);
  }
  EXPECT_NEAR(kf.a(), 0.02, 0.003);
  EXPECT_NEAR(kf.b(), 4.0, 0.05);
  EXPECT_LT(kf.SigmaAt(0.0), 0.05);
}

TEST(LineKalmanTest, UncertaintyGrowsWithoutEvidenceAndAwayFromTheVehicle) {
  LineKalman kf(LineKalmanOptions{}, 0.0, 3.0);
  kf.Update({{0.0, 3.0}, {10.0, 3.0}}, 0.2);
  const double before = kf.SigmaAt(0.0);
  kf.Predict(100.0);
  EXPECT_GT(kf.SigmaAt(0.0), before);
  EXPECT_GT(kf.SigmaAt(30.0), kf.SigmaAt(0.0));
}

TEST(LineKalmanTest, OnePointMovesTheOffsetNotTheSlope) {
  LineKalman kf(LineKalmanOptions{}, 0.0, 3.0);
  kf.Update({{0.0, 3.4}}, 0.1);
  EXPECT_GT(kf.b(), 3.3);
  EXPECT_NEAR(kf.a(), 0.0, 1e-9);
}

}  // namespace
}  // namespace fleetslam
