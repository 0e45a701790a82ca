#include "core/ekf/measurement_models.h"

#include <gtest/gtest.h>

#include <functional>

namespace fleetslam {
namespace ctra {
namespace {

// Checks H = -d residual / dx numerically.
void ExpectJacobian(const std::function<Linearization(const State&)>& model, const State& x) {
  const Linearization l = model(x);
  for (int j = 0; j < kDim; ++j) {
    State xp = x, xm = x;
    xp(j) += 1e-6;
    xm(j) -= 1e-6;
    const MeasurementVector d = -(model(xp).residual - model(xm).residual) / 2e-6;
    for (Eigen::Index i = 0; i < d.size(); ++i) EXPECT_NEAR(l.H(i, j), d(i), 1e-7) << i << "," << j;
  }
}

State SomeState() {
  State x = State::Zero();
  x << 3.0, -2.0, 0.7, 9.0, 0.3, 0.5, 1.2, 0.12, 0.05, -0.03, 0.004, 1.03;
  return x;
}

TEST(MeasurementModelsTest, JacobiansMatchNumericDifferences) {
  const State x = SomeState();
  ExpectJacobian([](const State& s) { return WheelSpeedModel(s, 9.1, 0.1, 0.2); }, x);
  ExpectJacobian([](const State& s) { return ImuModel(s, Eigen::Vector3d(0.4, 1.1, 0.13), 0.3, 0.005); }, x);
  ExpectJacobian([](const State& s) { return GnssModel(s, {4.0, -1.0}, 2.0, {1.5, -0.4}); }, x);
  EgoVelocityEstimate e;
  e.velocity.velocity_vehicle_mps = Eigen::Vector2d(9.0, 0.2);
  e.velocity.yaw_rate_radps = 0.12;
  e.covariance = Eigen::Vector3d(0.01, 0.02, 0.001).asDiagonal();
  ExpectJacobian([&](const State& s) { return RadarEgoVelocityModel(s, e, 1.0); }, x);
}

TEST(MeasurementModelsTest, RadarRowsFollowTheEstimatorModel) {
  const State x = SomeState();
  EgoVelocityEstimate e;
  e.velocity.velocity_vehicle_mps = Eigen::Vector2d(9.5, 0.0);
  e.velocity.yaw_rate_radps = 0.2;
  e.covariance << 0.01, 0, 0.001, 0, 0, 0, 0.001, 0, 0.0004;
  e.model = EgoMotionModel::kNoSideSlip;
  const Linearization l = RadarEgoVelocityModel(x, e, 2.0);
  ASSERT_EQ(l.residual.size(), 2);
  EXPECT_NEAR(l.residual(0), 0.5, 1e-12);
  EXPECT_NEAR(l.residual(1), 0.2 - (1.03 * 0.12 - 0.004), 1e-12);
  EXPECT_NEAR(l.R(0, 1), 0.002, 1e-15);
  EXPECT_NEAR(l.R(1, 1), 0.0008, 1e-15);
  EXPECT_EQ(WheelSpeedModel(x, 9.0, 0.1, 0.0).residual.size(), 1);
  // GNSS antenna ahead of the origin: at heading 90 deg it lies north of the origin.
  State north = State::Zero();
  north(kTheta) = 1.5707963267948966;
  EXPECT_NEAR(GnssModel(north, {0.0, 2.0}, 1.0, {2.0, 0.0}).residual.norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace ctra
}  // namespace fleetslam
