// Planar dead reckoning from wheel speed and IMU yaw rate: the motion prior the service uses until the CTRA
// EKF of seed 003 section 4.3 replaces it. Between measurements speed and yaw rate are held constant and the
// pose follows the exact circular arc (unicycle model).
//
// Messages of different sensors may arrive slightly out of time order; a measurement older than the latest
// propagation time updates the held speed / yaw rate from that time on but never moves the pose backwards.
#pragma once

#include <cstdint>
#include <optional>

#include "core/transform/rigid2.h"

namespace fleetslam {

class DeadReckoning {
 public:
  DeadReckoning() = default;

  void AddWheelSpeed(int64_t stamp_ns, double speed_mps);
  void AddYawRate(int64_t stamp_ns, double yaw_rate_radps);

  // Pose at `stamp_ns`, extrapolated from the latest state (never earlier than the latest propagation time).
  Rigid2d PoseAt(int64_t stamp_ns) const;
  // Advances the state to `stamp_ns` (no-op for earlier times).
  void AdvanceTo(int64_t stamp_ns);

  double distance_travelled_m() const { return distance_m_; }
  bool has_speed() const { return has_speed_; }

 private:
  static Rigid2d Propagate(const Rigid2d& pose, double speed_mps, double yaw_rate_radps, double dt_s);

  std::optional<int64_t> stamp_ns_;  // time of `pose_`
  Rigid2d pose_;
  double speed_mps_ = 0.0;
  double yaw_rate_radps_ = 0.0;
  bool has_speed_ = false;
  double distance_m_ = 0.0;
};

}  // namespace fleetslam
