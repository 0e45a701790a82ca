// The 12-state CTRA extended Kalman filter of seed 003 section 4.3 (Algorithm 4.1): motion model
// ctra_model.h, measurement models measurement_models.h, options ekf_options.h.
//
// Asynchronous sensors: every message is applied at its own time stamp (predict to it, then update).
// A late message (older than the latest applied one by at most replay_window_s) is inserted at its time
// and the messages after it are re-filtered from the stored state before it, so arrival order does not
// change the estimate. Outliers are rejected by innovation gating (counted, not an error).
//
// RelativeMotion(t0, t1) is the factor the pose graph takes from the filter: T_0_1 = T_world_0^-1 T_world_1
// and its covariance from the joint distribution of the two poses. The cross-covariance of the filter's
// errors at two times is C(k1, k0) = A_k1 ... A_k0+1 P_k0 with A_k = (I - K_k H_k) F_k, the linearised
// propagation of the estimation error, so every stored step keeps (I - K H) and its prior state (F is
// recomputed). Note: when GNSS is fused, the relative motion carries GNSS information; a pose graph that
// also adds GNSS priors from the same fixes counts them twice (use a filter without GNSS for the factors).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <variant>

#include "core/common/status.h"
#include "core/ekf/ctra_model.h"
#include "core/ekf/ekf_options.h"
#include "core/geo/local_enu.h"
#include "core/radar/ego_velocity.h"
#include "core/sensor/sensor_data.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

enum class UpdateOutcome : uint8_t { kApplied, kRejectedByGate };

struct CtraEkfStats {
  int applied = 0;
  int rejected_by_gate = 0;
  int late_inserted = 0;      // late messages within the replay window
  int refused_too_old = 0;    // late messages beyond it (OUT_OF_RANGE)
  int replayed_updates = 0;   // re-filtered messages
  int forced_after_gating = 0;  // applied ungated after max_consecutive_gated rejections
};

struct CtraEstimate {
  int64_t stamp_ns = 0;
  ctra::State x = ctra::State::Zero();
  ctra::Covariance P = ctra::Covariance::Zero();

  Rigid2d T_world_vehicle() const { return Rigid2d({x(ctra::kX), x(ctra::kY)}, x(ctra::kTheta)); }
};

struct RelativeMotionEstimate {
  int64_t t0_ns = 0, t1_ns = 0;
  Rigid2d T_0_1;                                          // vehicle at t1 in the vehicle frame at t0
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of (x, y, yaw) of T_0_1
};

class CtraEkf {
 public:
  // INVALID_ARGUMENT for invalid options. `gnss_antenna_vehicle_m`: antenna position in the vehicle frame.
  static StatusOr<CtraEkf> Create(const CtraEkfOptions& options,
                                  const Eigen::Vector2d& gnss_antenna_vehicle_m = Eigen::Vector2d::Zero());

  // Optional explicit prior; FAILED_PRECONDITION once a message was applied.
  Status Initialize(int64_t stamp_ns, const ctra::State& x, const ctra::Covariance& P);

  // INVALID_ARGUMENT for non-finite values (or a GNSS fix without position), OUT_OF_RANGE for a message
  // older than the replay window or the history.
  StatusOr<UpdateOutcome> AddWheelSpeed(int64_t stamp_ns, const WheelSpeed& wheel_speed);
  StatusOr<UpdateOutcome> AddImu(int64_t stamp_ns, const Imu& imu);
  StatusOr<UpdateOutcome> AddGnss(int64_t stamp_ns, const GnssFix& fix);
  StatusOr<UpdateOutcome> AddRadarEgoVelocity(const EgoVelocityEstimate& estimate);  // at estimate.stamp_ns

  // State at any time within the history (predicted from the last message before it); OUT_OF_RANGE outside.
  StatusOr<CtraEstimate> EstimateAt(int64_t stamp_ns) const;
  // INVALID_ARGUMENT if t0 > t1; OUT_OF_RANGE outside the history.
  StatusOr<RelativeMotionEstimate> RelativeMotion(int64_t t0_ns, int64_t t1_ns) const;

  const CtraEkfStats& stats() const { return stats_; }
  std::optional<int64_t> latest_stamp_ns() const;
  const std::optional<LocalEnuConverter>& enu() const { return enu_; }

 private:
  struct WheelMeasurement { double speed_mps; };
  struct ImuMeasurement { Eigen::Vector3d accel_gyro; };
  struct GnssMeasurement { Eigen::Vector2d antenna_world_m; double stddev_m; };
  using Measurement =
      std::variant<std::monostate, WheelMeasurement, ImuMeasurement, GnssMeasurement, EgoVelocityEstimate>;
  struct Step {
    int64_t stamp_ns = 0;
    Measurement measurement;
    ctra::State x;         // posterior
    ctra::Covariance P;    // posterior
    ctra::Jacobian IKH;    // I - K H of this step's update (identity when none or gated)
    bool gated = false;
    bool forced = false;  // applied ungated after a streak of rejections
    std::array<int, 4> consecutive_gated{};  // per sensor kind (wheel, IMU, GNSS, radar) up to this step
    std::optional<int64_t> last_wheel_speed_ns;  // the latest wheel speed up to this step
    std::optional<int64_t> last_imu_ns;          // the latest IMU up to this step
  };

  CtraEkf(const CtraEkfOptions& options, const Eigen::Vector2d& antenna) : options_(options), antenna_(antenna) {}

  StatusOr<UpdateOutcome> Add(int64_t stamp_ns, Measurement m);
  Step Apply(const Step& previous, int64_t stamp_ns, const Measurement& m) const;
  // Predicts (x, P) over dt in sub-steps; *F (optional) receives the product of the sub-step Jacobians.
  void Predict(double dt_s, ctra::State* x, ctra::Covariance* P, ctra::Jacobian* F) const;
  // Index of the last step with stamp <= t, or OUT_OF_RANGE.
  StatusOr<size_t> StepAtOrBefore(int64_t stamp_ns) const;
  void InitializeDefault(int64_t stamp_ns);

  CtraEkfOptions options_;
  Eigen::Vector2d antenna_;
  std::optional<LocalEnuConverter> enu_;
  std::deque<Step> history_;
  CtraEkfStats stats_;
};

}  // namespace fleetslam
