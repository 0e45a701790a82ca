#include "core/ekf/ctra_model.h"

#include <gtest/gtest.h>

#include <random>

namespace fleetslam {
namespace ctra {
namespace {

State RandomState(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State x;
  for (int i = 0; i < kDim; ++i) x(i) = u(*rng);
  x(kVx) = 8.0 + 3.0 * u(*rng);
  x(kGw) = 1.0 + 0.05 * u(*rng);
  x(kTheta) = 3.0 * u(*rng);
  return x;
}

TEST(CtraModelTest, JacobianMatchesCentralDifferences) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const State x = RandomState(&rng);
    const double dt = 0.05;
    const Jacobian F = PredictJacobian(x, dt);
    for (int j = 0; j < kDim; ++j) {
      const double h = 1e-6;
      State xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      const State col = (Predict(xp, dt) - Predict(xm, dt)) / (2 * h);
      for (int i = 0; i < kDim; ++i) EXPECT_NEAR(F(i, j), col(i), 1e-7) << "d" << i << "/d" << j;
    }
  }
}

TEST(CtraModelTest, SteadyTurnWithCentripetalAccelerationKeepsZeroSideSlip) {
  // An accelerometer in a steady turn reads a_y = w v_x. With the w x v term the body velocity stays (v, 0)
  // and the vehicle drives the circle of radius v / w.
  const double v = 10.0, w = 0.2;
  State x = State::Zero();
  x(kVx) = v;
  x(kW) = w;
  x(kGw) = 1.0;
  x(kAy) = w * v;
  const double period = 2.0 * 3.14159265358979 / w;
  const int n = 31416;
  for (int i = 0; i < n; ++i) x = Predict(x, period / n);
  EXPECT_NEAR(x(kVx), v, 1e-3);
  EXPECT_NEAR(x(kVy), 0.0, 1e-3);
  EXPECT_NEAR(x(kX), 0.0, 0.05);
  EXPECT_NEAR(x(kY), 0.0, 0.05);
}

TEST(CtraModelTest, BiasesAndGainCorrectTheReadings) {
  State x = State::Zero();
  x(kAx) = 1.5;   // accelerometer reads 1.5
  x(kBax) = 0.5;  // of which 0.5 is bias
  x(kW) = 0.1;
  x(kGw) = 1.1;
  x(kBw) = 0.01;
  EXPECT_NEAR(TrueYawRate(x), 0.1 * 1.1 - 0.01, 1e-15);
  const State y = Predict(x, 1.0);
  EXPECT_NEAR(y(kVx), 1.0, 1e-12);
  EXPECT_NEAR(y(kX), 0.5, 1e-12);
  EXPECT_NEAR(y(kTheta), 0.1, 1e-12);
  const Covariance Q = ProcessNoiseCovariance(ProcessNoise{}, 0.5);
  EXPECT_NEAR(Q(kAx, kAx), 2.0, 1e-12);  // (2 m/s^3)^2 * 0.5 s
}

}  // namespace
}  // namespace ctra
}  // namespace fleetslam
