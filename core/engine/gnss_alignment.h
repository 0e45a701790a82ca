// Places a vehicle's odometry frame in the map's world frame (local ENU at the map's geodetic origin) from
// its GNSS fixes, so that every vehicle of a fleet maps into the same frame.
//
// The EKF integrates in an odometry frame that starts at the vehicle's first pose. Each GNSS fix pairs the
// antenna's ENU position with the antenna's odometry-frame position at the fix time. Once min_fixes fixes span
// min_baseline_m of travel, T_world_odom is the weighted least-squares rigid fit of the pairs
// (core/transform/rigid_alignment.h, weights 1 / sigma_i^2), and is then frozen: the map is built at poses
// that do not jump.
// The heading error of the fit is about sigma / (baseline sqrt(n / 2)); the defaults (5 fixes over 80 m at
// the few-metre accuracy of single-point GNSS) give about 1 degree.
// Until then the caller holds its map insertions back; a vehicle that has sent no fix within
// max_first_fix_wait_s, or no usable alignment within max_wait_s, maps in its odometry frame
// (T_world_odom = identity), as a rig without GNSS must.
// Drift after the fit is left to the pose graph, whose GNSS priors supersede this.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/transform/rigid2.h"

namespace fleetslam {

struct GnssAlignmentOptions {
  bool enabled = true;
  int min_fixes = 5;
  double min_baseline_m = 80.0;       // largest distance between the fixes' odometry positions
  double max_fix_stddev_m = 10.0;     // worse fixes are ignored
  double max_wait_s = 60.0;           // from the first message; then the odometry frame is the world frame
  double max_first_fix_wait_s = 10.0; // without any fix by then the rig is taken to have no GNSS
  double max_rms_residual_m = 10.0;   // a fit worse than this (wrong fixes, slipping odometry) is not accepted

  bool IsValid(std::string* error) const;
};

enum class AlignmentState : uint8_t {
  kWaiting,    // collecting fixes; the caller holds map insertions back
  kAligned,    // T_world_odom from GNSS
  kOdometry,   // no usable GNSS in time (or disabled): the odometry frame is the world frame
};
const char* AlignmentStateName(AlignmentState state);

class GnssAlignment {
 public:
  explicit GnssAlignment(const GnssAlignmentOptions& options) : options_(options) {}

  // Advances time (any message); may give up waiting. `stamp_ns` must not go backwards by much; it is only
  // compared with the first stamp.
  void Observe(int64_t stamp_ns);
  // One fix: antenna position in the world frame (ENU), its 1-sigma accuracy, and the antenna position in the
  // odometry frame at the fix time. Ignored unless waiting.
  void AddFix(int64_t stamp_ns, const Eigen::Vector2d& antenna_world_m, double stddev_m,
              const Eigen::Vector2d& antenna_odom_m);

  // Stops waiting (end of the trajectory): the odometry frame becomes the world frame.
  void GiveUp() {
    if (state_ == AlignmentState::kWaiting) state_ = AlignmentState::kOdometry;
  }

  AlignmentState state() const { return state_; }
  // Identity unless aligned.
  const Rigid2d& T_world_odom() const { return T_world_odom_; }
  int fixes_used() const { return static_cast<int>(pairs_.size()); }
  double rms_residual_m() const { return rms_residual_m_; }

 private:
  struct Pair {
    Eigen::Vector2d world_m, odom_m;
    double weight = 1.0;
  };
  void TryFit();

  GnssAlignmentOptions options_;
  AlignmentState state_ = AlignmentState::kWaiting;
  std::optional<int64_t> first_stamp_ns_;
  bool any_fix_ = false;
  std::vector<Pair> pairs_;
  Rigid2d T_world_odom_;
  double rms_residual_m_ = 0.0;
};

}  // namespace fleetslam
