// Time stamps: int64 nanoseconds since the Unix epoch, named `stamp_ns` everywhere.
#pragma once

#include <cstdint>

namespace fleetslam {

inline constexpr double kNanosPerSecond = 1e9;

inline double NanosToSeconds(int64_t ns) { return static_cast<double>(ns) / kNanosPerSecond; }
inline int64_t SecondsToNanos(double s) { return static_cast<int64_t>(s * kNanosPerSecond); }

}  // namespace fleetslam
