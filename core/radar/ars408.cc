#include "core/radar/ars408.h"

#include <array>
#include <limits>

namespace fleetslam {
namespace ars408 {

const char* ClusterAmbigStateName(uint32_t code) {
  static constexpr std::array<const char*, 5> kNames = {"invalid", "ambiguous", "staggered ramp", "unambiguous",
                                                        "stationary candidates"};
  return code < kNames.size() ? kNames[code] : "unknown";
}

const char* ClusterInvalidStateName(uint32_t code) {
  static constexpr std::array<const char*, 18> kNames = {
      "valid",
      "invalid due to low RCS",
      "invalid due to near-field artefact",
      "invalid far range cluster because not confirmed in near range",
      "valid cluster with low RCS",
      "reserved",
      "invalid cluster due to high mirror probability",
      "invalid cluster because outside sensor field of view",
      "valid cluster with azimuth correction due to elevation",
      "valid cluster with high child probability",
      "valid cluster with high probability of being a 50 deg artefact",
      "valid cluster but no local maximum",
      "valid cluster with high artefact probability",
      "reserved",
      "invalid cluster because it is a harmonics",
      "valid cluster with above 95 m in near range",
      "valid cluster with high multi-target probability",
      "valid cluster with suspicious angle"};
  return code < kNames.size() ? kNames[code] : "unknown";
}

const char* ClusterDynPropName(uint32_t code) {
  static constexpr std::array<const char*, 8> kNames = {"moving",  "stationary",          "oncoming",
                                                        "stationary candidate", "unknown", "crossing stationary",
                                                        "crossing moving",      "stopped"};
  return code < kNames.size() ? kNames[code] : "unknown";
}

double QualityRmsFromCode(uint32_t code) {
  // Cluster_DistLong_rms / DistLat_rms / VrelLong_rms / VrelLat_rms signal values, codes 0x00..0x1E.
  static constexpr std::array<double, 31> kRms = {
      0.005, 0.006, 0.008, 0.011, 0.014, 0.018, 0.023, 0.029, 0.038, 0.049, 0.063,
      0.081, 0.105, 0.135, 0.174, 0.224, 0.288, 0.371, 0.478, 0.616, 0.794, 1.023,
      1.317, 1.697, 2.187, 2.817, 3.630, 4.676, 6.025, 7.762, 10.000};
  return code < kRms.size() ? kRms[code] : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace ars408
}  // namespace fleetslam
