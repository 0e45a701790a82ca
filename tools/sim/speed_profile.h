// How far along its path a vehicle or road user has driven at time t, and how fast: constant speed, a
// table of (t, s, v) samples with constant acceleration between them, or a plan that slows for bends.
#pragma once

#include <functional>
#include <vector>

#include "tools/sim/path.h"

namespace fleetslam::sim {

class SpeedProfile {
 public:
  struct Sample {
    double t_s = 0.0;
    double s_m = 0.0;  // distance driven since t = 0
    double v_mps = 0.0;
  };

  SpeedProfile() = default;
  static SpeedProfile Constant(double speed_mps);
  // Samples in time order; between two samples the acceleration is constant (s follows the trapezoid rule).
  static SpeedProfile FromSamples(std::vector<Sample> samples);
  // Integrates v(t) over [0, duration_s] in steps of dt_s (speeds are clamped to >= 0).
  static SpeedProfile FromSpeedFunction(const std::function<double(double t_s)>& speed_mps, double duration_s,
                                        double dt_s = 0.01);

  // Metres driven since t = 0 (negative before 0: extrapolated at the first speed, as after the last sample).
  double DistanceAt(double t_s) const;
  double SpeedAt(double t_s) const;
  double AccelerationAt(double t_s) const;

  // The profile of a road user driving the same speeds `delay_s` later, re-based so DistanceAt(0) = 0: with
  // start_s reduced by (gap + speed_at_0 * delay), a follower that brakes where the leader braked.
  SpeedProfile Delayed(double delay_s) const;

 private:
  std::size_t Segment(double t_s) const;  // index i with samples_[i].t_s <= t < samples_[i + 1].t_s

  std::vector<Sample> samples_;  // empty: constant speed
  double constant_mps_ = 0.0;
};

struct SpeedPlanOptions {
  double cruise_mps = 10.0;
  double max_lateral_accel_mps2 = 2.0;  // comfortable cornering; sets v <= sqrt(a_lat / |curvature|)
  double max_accel_mps2 = 1.5;
  double max_decel_mps2 = 2.5;
  double initial_speed_mps = -1.0;  // < 0: already at the planned speed at t = 0
};

// A driver who keeps to the cruise speed, slows down before bends and speeds up after them within the
// acceleration limits, from `start_s_m` on `path` for `duration_s`; on an open path stops at its end.
// The speed depends on the position only, so road users on one closed path at one cruise speed never
// catch up with each other.
SpeedProfile PlanSpeed(const Path& path, double start_s_m, const SpeedPlanOptions& options, double duration_s);

}  // namespace fleetslam::sim
