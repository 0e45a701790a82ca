#include "core/ekf/ctra_ekf.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/common/math.h"
#include "core/common/time.h"
#include "core/ekf/measurement_models.h"

namespace fleetslam {
namespace {

using ctra::kDim;

// Algorithm 4.1 measurement update in Joseph form. `gate`: reject an innovation beyond the chi-square gate.
// `force`: instead, inflate P by d^2 / gate first (a fading-memory step), so that a filter that has lost
// track accepts the measurement.
bool Update(const ctra::Linearization& l, const CtraEkfOptions& o, bool gate, bool force, ctra::State* x,
            ctra::Covariance* P, ctra::Jacobian* IKH) {
  const Eigen::Index m = l.residual.size();
  const double chi2 = o.gate_chi2[static_cast<size_t>(m - 1)];
  ctra::MeasurementCovariance S = l.H * *P * l.H.transpose() + l.R;
  Eigen::LDLT<ctra::MeasurementCovariance> ldlt(S);
  if (ldlt.info() != Eigen::Success) return false;
  const double d2 = l.residual.dot(ldlt.solve(l.residual));
  if (gate && d2 > chi2) return false;
  if (force && d2 > chi2) {
    *P *= d2 / chi2;
    S = l.H * *P * l.H.transpose() + l.R;
    ldlt.compute(S);
  }
  Eigen::Matrix<double, kDim, Eigen::Dynamic, 0, kDim, ctra::kMaxMeasurementDim> K =
      ldlt.solve(l.H * *P).transpose();  // P H^T S^-1, S symmetric
  if (!o.velocity_corrects_pose && l.H.leftCols(3).isZero()) K.topRows(3).setZero();  // x, y, theta
  *x += K * l.residual;
  (*x)(ctra::kTheta) = NormalizeAngle((*x)(ctra::kTheta));
  *IKH = ctra::Jacobian::Identity() - K * l.H;
  *P = *IKH * *P * IKH->transpose() + K * l.R * K.transpose();
  *P = 0.5 * (*P + P->transpose());
  return true;
}

}  // namespace

StatusOr<CtraEkf> CtraEkf::Create(const CtraEkfOptions& options, const Eigen::Vector2d& gnss_antenna_vehicle_m) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("ctra ekf options: " + error);
  if (!gnss_antenna_vehicle_m.allFinite()) return InvalidArgument("ctra ekf: gnss antenna position must be finite");
  CtraEkf ekf(options, gnss_antenna_vehicle_m);
  if (options.geodetic_origin) {
    StatusOr<LocalEnuConverter> enu = LocalEnuConverter::Create(*options.geodetic_origin);
    if (!enu.ok()) return enu.status();
    ekf.enu_ = std::move(*enu);
  }
  return ekf;
}

Status CtraEkf::Initialize(int64_t stamp_ns, const ctra::State& x, const ctra::Covariance& P) {
  if (!history_.empty()) return FailedPrecondition("ctra ekf: Initialize() after the first message");
  if (!x.allFinite() || !P.allFinite()) return InvalidArgument("ctra ekf: initial state must be finite");
  Step s;
  s.stamp_ns = stamp_ns;
  s.x = x;
  s.P = P;
  s.IKH.setIdentity();
  history_.push_back(s);
  return Status::Ok();
}

void CtraEkf::InitializeDefault(int64_t stamp_ns) {
  const CtraEkfOptions& o = options_;
  ctra::State x = ctra::State::Zero();
  x(ctra::kGw) = 1.0;
  ctra::State sigma;
  sigma << o.initial_position_stddev_m, o.initial_position_stddev_m, o.initial_heading_stddev_rad,
      o.initial_speed_stddev_mps, o.initial_speed_stddev_mps, o.initial_accel_stddev_mps2, o.initial_accel_stddev_mps2,
      o.initial_yaw_rate_stddev_radps, o.initial_accel_bias_stddev_mps2, o.initial_accel_bias_stddev_mps2,
      o.initial_yaw_rate_bias_stddev_radps, o.initial_yaw_rate_gain_stddev;
  const Status ignored = Initialize(stamp_ns, x, sigma.cwiseAbs2().asDiagonal());
  (void)ignored;  // cannot fail: history is empty and the values are finite
}

void CtraEkf::Predict(double dt_s, ctra::State* x, ctra::Covariance* P, ctra::Jacobian* F) const {
  if (F) F->setIdentity();
  if (!(dt_s > 0.0)) return;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / options_.max_predict_step_s - 1e-9)));
  const double h = dt_s / n;
  const ctra::Covariance Q = ctra::ProcessNoiseCovariance(options_.process_noise, h);
  for (int i = 0; i < n; ++i) {
    const ctra::Jacobian Fi = ctra::PredictJacobian(*x, h);  // Algorithm 4.1 time update
    *x = ctra::Predict(*x, h);
    (*x)(ctra::kTheta) = NormalizeAngle((*x)(ctra::kTheta));
    if (P) *P = Fi * *P * Fi.transpose() + Q;
    if (F) *F = Fi * *F;
  }
}

CtraEkf::Step CtraEkf::Apply(const Step& previous, int64_t stamp_ns, const Measurement& m) const {
  Step s;
  s.stamp_ns = stamp_ns;
  s.measurement = m;
  s.x = previous.x;
  s.P = previous.P;
  s.IKH.setIdentity();
  Predict(NanosToSeconds(stamp_ns - previous.stamp_ns), &s.x, &s.P, nullptr);
  const CtraEkfOptions& o = options_;
  std::optional<ctra::Linearization> l;
  s.consecutive_gated = previous.consecutive_gated;
  if (const auto* w = std::get_if<WheelMeasurement>(&m)) {
    l = ctra::WheelSpeedModel(s.x, w->speed_mps, o.wheel_speed_stddev_mps, o.zero_lateral_speed_stddev_mps);
  } else if (const auto* i = std::get_if<ImuMeasurement>(&m)) {
    l = ctra::ImuModel(s.x, i->accel_gyro, o.imu_accel_stddev_mps2, o.imu_gyro_stddev_radps);
  } else if (const auto* g = std::get_if<GnssMeasurement>(&m)) {
    l = ctra::GnssModel(s.x, g->antenna_world_m, g->stddev_m, antenna_);
  } else if (const auto* r = std::get_if<EgoVelocityEstimate>(&m)) {
    const bool gyro = previous.last_imu_ns && NanosToSeconds(stamp_ns - *previous.last_imu_ns) < 1.0;
    l = ctra::RadarEgoVelocityModel(s.x, *r, o.radar_covariance_scale, o.radar_yaw_rate_with_gyro || !gyro);
  }
  s.last_wheel_speed_ns = previous.last_wheel_speed_ns;
  if (std::holds_alternative<WheelMeasurement>(m)) s.last_wheel_speed_ns = stamp_ns;
  s.last_imu_ns = previous.last_imu_ns;
  if (std::holds_alternative<ImuMeasurement>(m)) s.last_imu_ns = stamp_ns;
  if (!l) return s;
  int& streak = s.consecutive_gated[static_cast<size_t>(m.index() - 1)];  // variant index 1..4 = sensor kind
  // A Doppler fit that locks onto a large mover (a bus passing a radar fills most of its detections) stays
  // wrong for as long as the mover is in view: forcing it in would corrupt the filter. With wheel speed
  // fused within the last second, the wheels keep the filter honest and a gated radar estimate stays out.
  const bool radar_with_wheels =
      std::holds_alternative<EgoVelocityEstimate>(m) && s.last_wheel_speed_ns &&
      NanosToSeconds(stamp_ns - *s.last_wheel_speed_ns) < 1.0;
  const bool forced = o.max_consecutive_gated > 0 && streak >= o.max_consecutive_gated && !radar_with_wheels;
  s.gated = !Update(*l, o, o.gate_innovations && !forced, forced, &s.x, &s.P, &s.IKH);
  s.forced = forced && !s.gated;
  streak = s.gated ? streak + 1 : 0;
  return s;
}

StatusOr<UpdateOutcome> CtraEkf::Add(int64_t stamp_ns, Measurement m) {
  if (history_.empty()) InitializeDefault(stamp_ns);
  const int64_t latest = history_.back().stamp_ns;
  if (stamp_ns < latest) {
    if (NanosToSeconds(latest - stamp_ns) > options_.replay_window_s || stamp_ns < history_.front().stamp_ns) {
      ++stats_.refused_too_old;
      return OutOfRange("ctra ekf: message at " + std::to_string(stamp_ns) + " ns is " +
                        std::to_string(NanosToSeconds(latest - stamp_ns)) + " s older than the latest (replay window " +
                        std::to_string(options_.replay_window_s) + " s)");
    }
    // Insert at its time and re-filter everything after it.
    const auto first_later = std::upper_bound(history_.begin(), history_.end(), stamp_ns,
                                              [](int64_t t, const Step& s) { return t < s.stamp_ns; });
    std::vector<std::pair<int64_t, Measurement>> redo;
    for (auto it = first_later; it != history_.end(); ++it) redo.emplace_back(it->stamp_ns, it->measurement);
    history_.erase(first_later, history_.end());
    history_.push_back(Apply(history_.back(), stamp_ns, m));
    const bool gated = history_.back().gated;
    stats_.forced_after_gating += history_.back().forced;
    for (const auto& [t, measurement] : redo) history_.push_back(Apply(history_.back(), t, measurement));
    stats_.replayed_updates += static_cast<int>(redo.size());
    ++stats_.late_inserted;
    ++(gated ? stats_.rejected_by_gate : stats_.applied);
    return gated ? UpdateOutcome::kRejectedByGate : UpdateOutcome::kApplied;
  }
  history_.push_back(Apply(history_.back(), stamp_ns, m));
  const bool gated = history_.back().gated;
  stats_.forced_after_gating += history_.back().forced;
  const int64_t horizon = history_.back().stamp_ns - SecondsToNanos(options_.history_s);
  while (history_.size() > 2 && history_[1].stamp_ns < horizon) history_.pop_front();
  ++(gated ? stats_.rejected_by_gate : stats_.applied);
  return gated ? UpdateOutcome::kRejectedByGate : UpdateOutcome::kApplied;
}

StatusOr<UpdateOutcome> CtraEkf::AddWheelSpeed(int64_t stamp_ns, const WheelSpeed& w) {
  if (!std::isfinite(w.speed_mps)) return InvalidArgument("wheel_speed.speed_mps: must be finite");
  return Add(stamp_ns, WheelMeasurement{w.speed_mps});
}

StatusOr<UpdateOutcome> CtraEkf::AddImu(int64_t stamp_ns, const Imu& imu) {
  if (!imu.angular_velocity_radps.allFinite() || !imu.linear_acceleration_mps2.allFinite()) {
    return InvalidArgument("imu: angular velocity and acceleration must be finite");
  }
  const Eigen::Vector3d z(imu.linear_acceleration_mps2.x(), imu.linear_acceleration_mps2.y(), imu.angular_velocity_radps.z());
  return Add(stamp_ns, ImuMeasurement{z});
}

StatusOr<UpdateOutcome> CtraEkf::AddGnss(int64_t stamp_ns, const GnssFix& fix) {
  if (fix.fix_type == GnssFixType::kNone) return InvalidArgument("gnss fix: fix type 'none' carries no position");
  if (!std::isfinite(fix.latitude_deg) || !std::isfinite(fix.longitude_deg) || !std::isfinite(fix.altitude_m) ||
      std::abs(fix.latitude_deg) > 90.0 || !std::isfinite(fix.horizontal_accuracy_m) || fix.horizontal_accuracy_m < 0.0) {
    return InvalidArgument("gnss fix: latitude, longitude, altitude and accuracy must be finite and in range");
  }
  const GeodeticPoint p{fix.latitude_deg, fix.longitude_deg, fix.altitude_m};
  if (!enu_) {
    StatusOr<LocalEnuConverter> enu = LocalEnuConverter::Create(p);  // the first fix is the ENU origin
    if (!enu.ok()) return InvalidArgument("gnss fix: " + enu.status().message());
    enu_ = std::move(*enu);
  }
  const double stddev = fix.horizontal_accuracy_m > 0.0 ? fix.horizontal_accuracy_m : options_.gnss_default_stddev_m;
  return Add(stamp_ns, GnssMeasurement{enu_->ToEnu(p).head<2>(), stddev});
}

StatusOr<UpdateOutcome> CtraEkf::AddRadarEgoVelocity(const EgoVelocityEstimate& e) {
  if (!e.velocity.velocity_vehicle_mps.allFinite() || !std::isfinite(e.velocity.yaw_rate_radps) || !e.covariance.allFinite()) {
    return InvalidArgument("radar ego velocity: values must be finite");
  }
  return Add(e.stamp_ns, e);
}

std::optional<int64_t> CtraEkf::latest_stamp_ns() const {
  if (history_.empty()) return std::nullopt;
  return history_.back().stamp_ns;
}

StatusOr<size_t> CtraEkf::StepAtOrBefore(int64_t stamp_ns) const {
  if (history_.empty()) return OutOfRange("ctra ekf: no message yet");
  if (stamp_ns < history_.front().stamp_ns) {
    return OutOfRange("ctra ekf: " + std::to_string(stamp_ns) + " ns is before the kept history");
  }
  if (NanosToSeconds(stamp_ns - history_.back().stamp_ns) > options_.max_extrapolation_s) {
    return OutOfRange("ctra ekf: " + std::to_string(stamp_ns) + " ns is beyond the latest message + max extrapolation");
  }
  const auto it = std::upper_bound(history_.begin(), history_.end(), stamp_ns,
                                   [](int64_t t, const Step& s) { return t < s.stamp_ns; });
  return static_cast<size_t>(it - history_.begin()) - 1;
}

StatusOr<CtraEstimate> CtraEkf::EstimateAt(int64_t stamp_ns) const {
  const StatusOr<size_t> k = StepAtOrBefore(stamp_ns);
  if (!k.ok()) return k.status();
  CtraEstimate e;
  e.stamp_ns = stamp_ns;
  e.x = history_[*k].x;
  e.P = history_[*k].P;
  Predict(NanosToSeconds(stamp_ns - history_[*k].stamp_ns), &e.x, &e.P, nullptr);
  return e;
}

StatusOr<RelativeMotionEstimate> CtraEkf::RelativeMotion(int64_t t0_ns, int64_t t1_ns) const {
  if (t0_ns > t1_ns) return InvalidArgument("ctra ekf: RelativeMotion needs t0 <= t1");
  const StatusOr<size_t> k0 = StepAtOrBefore(t0_ns), k1 = StepAtOrBefore(t1_ns);
  if (!k0.ok()) return k0.status();
  if (!k1.ok()) return k1.status();
  // Pose errors at t0 and t1 and their cross-covariance C10 = Cov(e_t1, e_t0) = (prod A) P_t0 (header).
  ctra::State x0 = history_[*k0].x, x1;
  ctra::Covariance P0 = history_[*k0].P, P1;
  ctra::Jacobian F;
  Predict(NanosToSeconds(t0_ns - history_[*k0].stamp_ns), &x0, &P0, nullptr);
  Eigen::Matrix<double, kDim, 3> M = P0.leftCols<3>();  // Cov(e, e_t0 pose), e = e_t0 so far
  x1 = x0;
  P1 = P0;
  int64_t t = t0_ns;
  for (size_t j = *k0 + 1; j <= *k1; ++j) {
    ctra::State x_prior = j == *k0 + 1 ? x0 : history_[j - 1].x;
    Predict(NanosToSeconds(history_[j].stamp_ns - t), &x_prior, nullptr, &F);
    M = history_[j].IKH * F * M;
    t = history_[j].stamp_ns;
  }
  if (*k1 > *k0) {
    x1 = history_[*k1].x;
    P1 = history_[*k1].P;
  }
  Predict(NanosToSeconds(t1_ns - t), &x1, &P1, &F);
  M = F * M;
  // T_0_1 = T_w0^-1 T_w1 and its Jacobians with respect to (X, Y, theta) at t0 and t1.
  const Eigen::Matrix2d R0t = Eigen::Rotation2Dd(x0(ctra::kTheta)).toRotationMatrix().transpose();
  const Eigen::Vector2d dp(x1(ctra::kX) - x0(ctra::kX), x1(ctra::kY) - x0(ctra::kY));
  const double s = std::sin(x0(ctra::kTheta)), c = std::cos(x0(ctra::kTheta));
  Eigen::Matrix3d J0 = Eigen::Matrix3d::Zero(), J1 = Eigen::Matrix3d::Zero();
  J0.topLeftCorner<2, 2>() = -R0t;
  J0.block<2, 1>(0, 2) = Eigen::Vector2d(-s * dp.x() + c * dp.y(), -c * dp.x() - s * dp.y());  // dR0^T/dtheta dp
  J0(2, 2) = -1.0;
  J1.topLeftCorner<2, 2>() = R0t;
  J1(2, 2) = 1.0;
  const Eigen::Matrix3d C10 = M.topRows<3>();
  const Eigen::Matrix3d cross = J1 * C10 * J0.transpose();
  RelativeMotionEstimate r;
  r.t0_ns = t0_ns;
  r.t1_ns = t1_ns;
  r.T_0_1 = Rigid2d(R0t * dp, NormalizeAngle(x1(ctra::kTheta) - x0(ctra::kTheta)));
  r.covariance = J0 * P0.topLeftCorner<3, 3>() * J0.transpose() + J1 * P1.topLeftCorner<3, 3>() * J1.transpose() +
                 cross + cross.transpose();
  r.covariance = 0.5 * (r.covariance + r.covariance.transpose());
  return r;
}

}  // namespace fleetslam
