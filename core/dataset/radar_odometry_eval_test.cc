// Real-data check of the CTRA EKF with the radar front end's Doppler ego-velocity as its only input (radar
// odometry), against nuScenes ground truth; holds the figures recorded in docs/radar-frontend.md ("The EKF
// alone").
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>

#include "core/common/math.h"
#include "core/dataset/ground_truth.h"
#include "core/dataset/nuscenes_reader.h"
#include "core/dataset/testing/nuscenes_fixture.h"
#include "core/ekf/ctra_ekf.h"
#include "core/radar/radar_frontend.h"

namespace fleetslam {
namespace {

// The CTRA EKF fed only with the front end's Doppler ego-velocity of each sample (2 Hz): radar odometry.
// Scored per sample pair with RelativeMotion() against the ground-truth relative pose. Bounds: the figures
// recorded in docs/radar-frontend.md ("The EKF alone"), errors 5 % above them; the mean NEES is held below 3,
// the value of a consistent 3-DOF covariance (recorded 0.27: pessimistic, which is the safe side).
TEST(RadarOdometryEvalTest, RadarOnlyEkfRelativeMotionOnScene0523) {
  const std::string path = testing::RealScene0523Path();
  FLEETSLAM_REQUIRE_SHARED_DATA(path);
  const StatusOr<NuScenesScene> read = ReadNuScenesScene(path);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  const NuScenesScene& scene = *read;
  const NuScenesSensorData& data = scene.sensor_data;
  auto frontend = RadarFrontend::Create(data.rig, RadarFrontendOptions{});
  CtraEkfOptions ekf_options;
  ekf_options.history_s = 30.0;
  auto ekf = CtraEkf::Create(ekf_options);
  ASSERT_TRUE(frontend.ok() && ekf.ok());
  std::vector<int64_t> stamps;
  for (const NuScenesSample& s : data.samples) {
    std::vector<StampedRadarScan> scans;
    for (int i : s.sweep_indices) scans.push_back({data.sweeps[i].stamp_ns, &data.sweeps[i].scan});
    const auto result = frontend->ProcessCycle(scans);
    ASSERT_TRUE(result.ok());
    if (!result->ego_velocity) continue;
    ASSERT_TRUE(ekf->AddRadarEgoVelocity(*result->ego_velocity).ok());
    stamps.push_back(result->stamp_ns);
  }
  double sq_t = 0, sq_yaw = 0, nees = 0;
  int n = 0;
  for (size_t i = 1; i < stamps.size(); ++i) {
    const auto rel = ekf->RelativeMotion(stamps[i - 1], stamps[i]);
    const auto a = InterpolatePose2d(scene.ground_truth.ego_poses, stamps[i - 1]);
    const auto b = InterpolatePose2d(scene.ground_truth.ego_poses, stamps[i]);
    if (!rel.ok() || !a.ok() || !b.ok()) continue;
    const Rigid2d truth = a->inverse() * *b;
    const Eigen::Vector3d e(rel->T_0_1.x_m() - truth.x_m(), rel->T_0_1.y_m() - truth.y_m(),
                            NormalizeAngle(rel->T_0_1.yaw_rad() - truth.yaw_rad()));
    sq_t += e.head<2>().squaredNorm();
    sq_yaw += e(2) * e(2);
    nees += e.dot(rel->covariance.inverse() * e);
    ++n;
  }
  ASSERT_GE(n, 39);  // recorded 39 pairs of the 40 samples
  const auto whole = ekf->RelativeMotion(stamps.front(), stamps.back());
  const auto a = InterpolatePose2d(scene.ground_truth.ego_poses, stamps.front());
  const auto b = InterpolatePose2d(scene.ground_truth.ego_poses, stamps.back());
  ASSERT_TRUE(whole.ok() && a.ok() && b.ok());
  const Rigid2d truth = a->inverse() * *b;
  const double translation_rmse_m = std::sqrt(sq_t / n);
  const double yaw_rmse_deg = std::sqrt(sq_yaw / n) * 180.0 / kPi;
  const double mean_nees = nees / n;
  const double end_point_error_m = (whole->T_0_1.translation() - truth.translation()).norm();
  const double end_yaw_error_deg = NormalizeAngle(whole->T_0_1.yaw_rad() - truth.yaw_rad()) * 180.0 / kPi;
  std::printf("[radar-only EKF] %d sample pairs (~0.5 s): translation rmse %.3f m, yaw rmse %.3f deg, mean NEES %.2f |"
              " whole scene (%.1f m): end-point error %.2f m (sigma %.2f m), yaw error %.2f deg (sigma %.2f deg)\n",
              n, translation_rmse_m, yaw_rmse_deg, mean_nees, truth.translation().norm(), end_point_error_m,
              std::sqrt(whole->covariance(0, 0) + whole->covariance(1, 1)), end_yaw_error_deg,
              std::sqrt(whole->covariance(2, 2)) * 180.0 / kPi);
  EXPECT_LT(translation_rmse_m, 1.05 * 0.077);
  EXPECT_LT(yaw_rmse_deg, 1.05 * 0.647);
  EXPECT_LT(mean_nees, 3.0);
  EXPECT_LT(end_point_error_m, 1.05 * 9.54);
  EXPECT_LT(std::abs(end_yaw_error_deg), 1.05 * 9.80);
}

}  // namespace
}  // namespace fleetslam
