#include "core/odometry/dead_reckoning.h"

#include <cmath>

#include "core/common/time.h"

namespace fleetslam {

Rigid2d DeadReckoning::Propagate(const Rigid2d& pose, double v, double w, double dt) {
  if (dt <= 0.0) return pose;
  const double th = pose.yaw_rad();
  double dx, dy;
  if (std::abs(w) < 1e-9) {
    dx = v * dt * std::cos(th);
    dy = v * dt * std::sin(th);
  } else {
    // Exact arc of radius v / w.
    dx = v / w * (std::sin(th + w * dt) - std::sin(th));
    dy = v / w * (-std::cos(th + w * dt) + std::cos(th));
  }
  return Rigid2d(pose.translation() + Eigen::Vector2d(dx, dy), th + w * dt);
}

void DeadReckoning::AdvanceTo(int64_t stamp_ns) {
  if (!stamp_ns_) {
    stamp_ns_ = stamp_ns;
    return;
  }
  if (stamp_ns <= *stamp_ns_) return;
  const double dt = NanosToSeconds(stamp_ns - *stamp_ns_);
  pose_ = Propagate(pose_, speed_mps_, yaw_rate_radps_, dt);
  distance_m_ += std::abs(speed_mps_) * dt;
  stamp_ns_ = stamp_ns;
}

void DeadReckoning::AddWheelSpeed(int64_t stamp_ns, double speed_mps) {
  AdvanceTo(stamp_ns);
  speed_mps_ = speed_mps;
  has_speed_ = true;
}

void DeadReckoning::AddYawRate(int64_t stamp_ns, double yaw_rate_radps) {
  AdvanceTo(stamp_ns);
  yaw_rate_radps_ = yaw_rate_radps;
}

Rigid2d DeadReckoning::PoseAt(int64_t stamp_ns) const {
  if (!stamp_ns_ || stamp_ns <= *stamp_ns_) return pose_;
  return Propagate(pose_, speed_mps_, yaw_rate_radps_, NanosToSeconds(stamp_ns - *stamp_ns_));
}

}  // namespace fleetslam
