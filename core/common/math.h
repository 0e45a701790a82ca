// Small numeric helpers.
#pragma once

#include <cmath>

namespace fleetslam {

inline constexpr double kPi = 3.14159265358979323846;

// Wraps an angle to [-pi, pi).
inline double NormalizeAngle(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

inline double Clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace fleetslam
