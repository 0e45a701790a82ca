#include "core/radar/ego_velocity.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "core/common/testing/invalid_options.h"
#include "core/radar/testing/simulated_radar.h"

namespace fleetslam {
namespace {

TEST(EgoVelocityTest, OptionsAreValidated) {
  testing::ExpectErrorsNameTheirKeys<EgoVelocityOptions>({
      FLEETSLAM_SPOIL(inlier_threshold_mps, 0.0),
      FLEETSLAM_SPOIL(max_iterations, 0),
      FLEETSLAM_SPOIL(confidence, 1.0),
      FLEETSLAM_SPOIL(min_inliers, 0),
      FLEETSLAM_SPOIL(min_inlier_fraction, 1.5),
      FLEETSLAM_SPOIL(refinement_passes, -1),
      FLEETSLAM_SPOIL(max_velocity_stddev_mps, 0.0),
      FLEETSLAM_SPOIL(max_yaw_rate_stddev_radps, 0.0),
      FLEETSLAM_SPOIL(systematic_velocity_stddev_mps, -0.05),
      FLEETSLAM_SPOIL(systematic_yaw_rate_stddev_radps, -0.01),
      FLEETSLAM_SPOIL(static_threshold_sigmas, -3.0),
      FLEETSLAM_SPOIL(max_static_threshold_mps, 0.0),
      FLEETSLAM_SPOIL(known_yaw_rate_radps, std::nan("")),
  });
}

std::vector<DopplerObservation> ToObservations(const SensorRig& rig, const std::vector<RadarScan>& scans) {
  std::vector<DopplerObservation> obs;
  for (size_t i = 0; i < scans.size(); ++i) {
    for (const RadarDetection& d : scans[i].detections) obs.push_back(MakeDopplerObservation(d, rig.radars[i], 0.1));
  }
  return obs;
}

EgoVelocity Ego(double vx, double vy, double w) {
  EgoVelocity e;
  e.velocity_vehicle_mps = Eigen::Vector2d(vx, vy);
  e.yaw_rate_radps = w;
  return e;
}

TEST(EgoVelocityTest, FiveRadarsRecoverTheFullVelocityWithinTheNoise) {
  const SensorRig rig = testing::NuScenesLikeRig();
  const EgoVelocity truth = Ego(8.0, 0.3, 0.2);
  std::mt19937 rng(7);
  const auto obs = ToObservations(rig, testing::Observe(rig, truth, testing::RandomStaticPoints(400, &rng), 0.1, &rng));
  const StatusOr<EgoVelocityEstimate> est = EstimateEgoVelocity(obs, EgoVelocityOptions{});
  ASSERT_TRUE(est.ok()) << est.status().ToString();
  const Eigen::Vector3d err(est->velocity.velocity_vehicle_mps.x() - 8.0,
                            est->velocity.velocity_vehicle_mps.y() - 0.3, est->velocity.yaw_rate_radps - 0.2);
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(err(k)), 4.0 * std::sqrt(est->covariance(k, k))) << k;
  EXPECT_LT(std::abs(err(0)), 0.03);
  EXPECT_LT(std::abs(err(2)), 0.01);
  // No outliers were simulated: only the 0.3 % of Gaussian noise beyond 3 sigma falls outside the threshold.
  EXPECT_GE(est->num_inliers, static_cast<int>(0.99 * static_cast<double>(obs.size())));
  EXPECT_NEAR(est->residual_rms_mps, 0.1, 0.02);
}

TEST(EgoVelocityTest, CovarianceIsConsistentOverManyTrials) {
  const SensorRig rig = testing::NuScenesLikeRig();
  const EgoVelocity truth = Ego(5.0, -0.1, -0.15);
  std::mt19937 rng(11);
  double nees_sum = 0.0;
  const int trials = 100;
  EgoVelocityOptions options;  // the simulation has no systematic errors
  options.systematic_velocity_stddev_mps = options.systematic_yaw_rate_stddev_radps = 0.0;
  for (int t = 0; t < trials; ++t) {
    const auto obs = ToObservations(rig, testing::Observe(rig, truth, testing::RandomStaticPoints(150, &rng), 0.1, &rng));
    const auto est = EstimateEgoVelocity(obs, options);
    ASSERT_TRUE(est.ok());
    const Eigen::Vector3d e(est->velocity.velocity_vehicle_mps.x() - 5.0, est->velocity.velocity_vehicle_mps.y() + 0.1,
                            est->velocity.yaw_rate_radps + 0.15);
    nees_sum += e.dot(est->covariance.inverse() * e);
  }
  // Mean NEES of a consistent 3-dof estimate is 3 (+- about 0.5 at 100 trials).
  EXPECT_GT(nees_sum / trials, 2.2);
  EXPECT_LT(nees_sum / trials, 4.0);
}

TEST(EgoVelocityTest, MovingTargetsAreOutliersAndLabelledDynamic) {
  const SensorRig rig = testing::NuScenesLikeRig();
  const EgoVelocity truth = Ego(10.0, 0.0, 0.05);
  std::mt19937 rng(3);
  std::vector<testing::SimTarget> targets = testing::RandomStaticPoints(200, &rng);
  const size_t num_static = targets.size();
  std::uniform_real_distribution<double> speed(-15.0, 15.0);
  for (const testing::SimTarget& t : testing::RandomStaticPoints(90, &rng)) {  // 30 % movers
    targets.push_back({t.position_vehicle_m, Eigen::Vector2d(speed(rng), speed(rng))});
  }
  // Keep the target kind per observation to score the labels.
  std::vector<DopplerObservation> obs;
  std::vector<int> kind;  // 0 static, 1 moving, 2 mover too slow along the line of sight to tell
  for (const RadarMount& m : rig.radars) {
    for (size_t i = 0; i < targets.size(); ++i) {
      RadarDetection d;
      if (!testing::Detect(m, truth, targets[i], 0.1, &rng, &d)) continue;
      obs.push_back(MakeDopplerObservation(d, m, 0.1));
      // A mover whose line-of-sight speed is below the threshold is indistinguishable from static.
      const Rigid2d T = m.T_vehicle_sensor_2d();
      const Eigen::Vector2d u = T.rotation() * Eigen::Vector2d(std::cos(d.azimuth_rad), std::sin(d.azimuth_rad));
      const double radial = std::abs(targets[i].velocity_vehicle_mps.dot(u));
      kind.push_back(i < num_static ? 0 : radial > 0.6 ? 1 : radial < 0.1 ? 0 : 2);
    }
  }
  std::vector<uint8_t> inlier;
  const auto est = EstimateEgoVelocity(obs, EgoVelocityOptions{}, &inlier);
  ASSERT_TRUE(est.ok()) << est.status().ToString();
  EXPECT_NEAR(est->velocity.velocity_vehicle_mps.x(), 10.0, 0.05);
  EXPECT_NEAR(est->velocity.yaw_rate_radps, 0.05, 0.01);
  int wrong = 0;
  for (size_t i = 0; i < obs.size(); ++i) wrong += kind[i] != 2 && (kind[i] == 1) == static_cast<bool>(inlier[i]);
  EXPECT_LT(wrong, static_cast<int>(obs.size()) / 50);
}

TEST(EgoVelocityTest, OneRadarNeedsTheNoSideSlipModel) {
  SensorRig rig;
  rig.radars = {testing::MakeMount("front", 3.4, 0.0, 0.0)};
  const EgoVelocity truth = Ego(6.0, 0.0, 0.25);
  std::mt19937 rng(5);
  const auto obs = ToObservations(rig, testing::Observe(rig, truth, testing::RandomStaticPoints(600, &rng), 0.1, &rng));
  const auto full = EstimateEgoVelocity(obs, EgoVelocityOptions{});
  ASSERT_FALSE(full.ok());
  EXPECT_EQ(full.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(full.status().message().find("not observable"), std::string::npos) << full.status().message();
  EgoVelocityOptions options;
  options.model = EgoMotionModel::kNoSideSlip;
  const auto est = EstimateEgoVelocity(obs, options);
  ASSERT_TRUE(est.ok()) << est.status().ToString();
  EXPECT_NEAR(est->velocity.velocity_vehicle_mps.x(), 6.0, 0.05);
  EXPECT_EQ(est->velocity.velocity_vehicle_mps.y(), 0.0);
  EXPECT_NEAR(est->velocity.yaw_rate_radps, 0.25, 0.02);
  EXPECT_EQ(est->covariance(1, 1), 0.0);
}

TEST(EgoVelocityTest, TranslationOnlyUsesTheGivenYawRate) {
  SensorRig rig;
  rig.radars = {testing::MakeMount("front", 3.4, 0.0, 0.0)};
  const EgoVelocity truth = Ego(6.0, 0.4, 0.1);
  std::mt19937 rng(9);
  const auto obs = ToObservations(rig, testing::Observe(rig, truth, testing::RandomStaticPoints(600, &rng), 0.1, &rng));
  EgoVelocityOptions options;
  options.model = EgoMotionModel::kTranslationOnly;
  options.known_yaw_rate_radps = 0.1;
  options.scoring = EgoVelocityOptions::Scoring::kRansac;
  const auto est = EstimateEgoVelocity(obs, options);
  ASSERT_TRUE(est.ok()) << est.status().ToString();
  EXPECT_NEAR(est->velocity.velocity_vehicle_mps.x(), 6.0, 0.05);
  EXPECT_NEAR(est->velocity.velocity_vehicle_mps.y(), 0.4, 0.05);
  EXPECT_EQ(est->velocity.yaw_rate_radps, 0.1);
}

TEST(EgoVelocityTest, TooFewObservationsIsAPreconditionFailure) {
  std::vector<DopplerObservation> obs(3);
  const auto est = EstimateEgoVelocity(obs, EgoVelocityOptions{});
  EXPECT_EQ(est.status().code(), StatusCode::kFailedPrecondition);
  EgoVelocityOptions bad;
  bad.inlier_threshold_mps = 0.0;
  EXPECT_EQ(EstimateEgoVelocity(obs, bad).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace fleetslam
