// Vehicle ego-motion from the Doppler of static detections of one scan cycle of all radars.
//
// With the geometry of doppler.h (seed 003 eq. 4.14 and 3.13-3.15), v_s = (v_x - w r_y, v_y + w r_x) in the
// vehicle frame for a radar at r, so every detection is one linear equation in (v_x, v_y, w):
//     r_dot = -[u_x, u_y, u_y r_x - u_x r_y] . (v_x, v_y, w)
// Moving targets and clutter are outliers. The estimate is MSAC (the truncated quadratic cost of MLESAC, Torr
// & Zisserman 2000) or plain RANSAC over minimal samples, then weighted least squares on the inliers, with
// the covariance (A^T W A)^-1 scaled by the reduced chi-square when that exceeds 1, plus systematic terms.
// Models: kFull estimates (v_x, v_y, w), observable with two or more radars at different positions;
// kNoSideSlip assumes v_y = 0 at the vehicle origin (rear axle) and estimates (v_x, w), observable from one
// radar off the rear axle; kTranslationOnly estimates (v_x, v_y) with the yaw rate given (e.g. a gyro).
// Inliers are the static detections; the rest are dynamic. This generalises the fixed speed threshold of
// seed 000 eq. 1, which ClassifyDynamicByOdometry() (doppler.h) keeps for when odometry gives the motion.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/radar/doppler.h"

namespace fleetslam {

enum class EgoMotionModel : uint8_t { kFull, kNoSideSlip, kTranslationOnly };
const char* EgoMotionModelName(EgoMotionModel model);

struct EgoVelocityOptions {
  EgoMotionModel model = EgoMotionModel::kFull;
  double known_yaw_rate_radps = 0.0;  // kTranslationOnly only
  enum class Scoring : uint8_t { kRansac, kMsac };
  Scoring scoring = Scoring::kMsac;
  // |r_dot - r_dot_static| up to which a detection supports a hypothesis in the consensus search, and the
  // floor of the static threshold below: 3 sigma of the ARS 408 datasheet Doppler noise (about 0.1 m/s).
  double inlier_threshold_mps = 0.3;
  // After the consensus the static / dynamic threshold adapts to the cycle's own Doppler noise:
  // clamp(static_threshold_sigmas * sigma, inlier_threshold_mps, max_static_threshold_mps), sigma the robust
  // scale 1.4826 * median |r| of the residuals below 3 * inlier_threshold_mps (gross outliers excluded).
  // On nuScenes ARS 408 data sigma is ~0.12 m/s, above the datasheet's 0.1. 0 sigmas: fixed threshold.
  double static_threshold_sigmas = 3.0;
  double max_static_threshold_mps = 1.0;
  int max_iterations = 200;        // upper bound; the adaptive count for `confidence` is usually far lower
  double confidence = 0.999;       // probability of drawing at least one all-inlier sample
  int min_inliers = 8;
  double min_inlier_fraction = 0.25;
  int refinement_passes = 2;       // re-select inliers with the least-squares solution and re-solve
  // Added in quadrature to the diagonal of the covariance: errors the residuals do not show, common to all
  // detections of a cycle: mount yaw calibration (0.3 deg at 10 m/s is 0.05 m/s across), the radars'
  // time offsets under acceleration (1 m/s^2 over 35 ms), the constant-velocity assumption across the cycle.
  double systematic_velocity_stddev_mps = 0.05;
  double systematic_yaw_rate_stddev_radps = 0.01;
  // An estimate whose standard deviation exceeds these is reported as not observable.
  double max_velocity_stddev_mps = 0.5;
  double max_yaw_rate_stddev_radps = 0.05;
  uint32_t random_seed = 1;        // the estimate is deterministic for a given input

  bool IsValid(std::string* error) const;
};

struct EgoVelocityEstimate {
  int64_t stamp_ns = 0;  // set by the caller (the cycle time); 0 here
  EgoMotionModel model = EgoMotionModel::kFull;
  EgoVelocity velocity;
  // Covariance of (v_x, v_y, w); rows and columns of parameters the model does not estimate are zero.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  int num_observations = 0;
  int num_inliers = 0;
  double residual_rms_mps = 0.0;      // of the inliers
  double residual_sigma_mps = 0.0;    // robust scale of the residuals (see static_threshold_sigmas)
  double static_threshold_mps = 0.0;  // |r_dot - r_dot_static| up to which a detection is static
  int iterations = 0;
};

// FAILED_PRECONDITION when too few observations, no consensus, or the model is not observable from them.
// `is_inlier` (optional) receives 1 for static, 0 for dynamic, per observation.
StatusOr<EgoVelocityEstimate> EstimateEgoVelocity(const std::vector<DopplerObservation>& observations,
                                                  const EgoVelocityOptions& options,
                                                  std::vector<uint8_t>* is_inlier = nullptr);

}  // namespace fleetslam
