// Continental ARS 408-21 cluster attributes: the one place where the sensor's numeric codes are named.
//
// Codes are those of the ARS 408-21 CAN message Cluster_2_Quality (0x702) and Cluster_1_General (0x701), as
// recorded in nuScenes' radar PCD files (fields ambig_state, invalid_state, dyn_prop, pdh0, *_rms).
// Seed 000 section 3.1 filters clusters on ClusterAmbigState and ClusterInvalidState; its keep-sets are
// Seed000AmbigKeepSet() / Seed000InvalidKeepSet() below. (Seed 000 speaks of "12 kinds" of invalid states;
// the sensor defines 18 codes, two of them reserved: all are listed here.)
#pragma once

#include <cstdint>
#include <initializer_list>

namespace fleetslam {
namespace ars408 {

// State of the Doppler (radial velocity) ambiguity solution.
enum class ClusterAmbigState : uint32_t {
  kInvalid = 0x0,
  kAmbiguous = 0x1,
  kStaggeredRamp = 0x2,
  kUnambiguous = 0x3,
  kStationaryCandidates = 0x4,
};

// Cluster validity state.
enum class ClusterInvalidState : uint32_t {
  kValid = 0x00,
  kInvalidLowRcs = 0x01,
  kInvalidNearFieldArtefact = 0x02,
  kInvalidFarRangeNotConfirmedInNearRange = 0x03,
  kValidLowRcs = 0x04,
  kReserved05 = 0x05,
  kInvalidHighMirrorProbability = 0x06,
  kInvalidOutsideFieldOfView = 0x07,
  kValidAzimuthCorrectionDueToElevation = 0x08,
  kValidHighChildProbability = 0x09,
  kValidHigh50DegArtefactProbability = 0x0A,
  kValidNoLocalMaximum = 0x0B,
  kValidHighArtefactProbability = 0x0C,
  kReserved0D = 0x0D,
  kInvalidHarmonics = 0x0E,
  kValidAbove95mInNearRange = 0x0F,
  kValidHighMultiTargetProbability = 0x10,
  kValidSuspiciousAngle = 0x11,
};

// Dynamic property the sensor assigns (its own moving/stationary guess; not used by the filters).
enum class ClusterDynProp : uint32_t {
  kMoving = 0, kStationary = 1, kOncoming = 2, kStationaryCandidate = 3,
  kUnknown = 4, kCrossingStationary = 5, kCrossingMoving = 6, kStopped = 7,
};

// False-alarm probability (artefact from multipath or similar): 0 invalid, 1 <25 %, 2 50 %, 3 75 %, 4 90 %,
// 5 99 %, 6 99.9 %, 7 <=100 %.
inline constexpr uint32_t kPdh0Max = 7;

const char* ClusterAmbigStateName(uint32_t code);    // "unknown" for codes outside the table
const char* ClusterInvalidStateName(uint32_t code);
const char* ClusterDynPropName(uint32_t code);

// Standard deviation in m (distance) or m/s (relative velocity) for a 5-bit *_rms code of
// Cluster_2_Quality: 0.005 * 2000^(code/30) rounded as in the sensor table, 0x0..0x1E; NaN for 0x1F
// ("invalid") and for codes outside 0..31.
double QualityRmsFromCode(uint32_t code);

// A set of state codes (0..63) as a bit mask.
class StateSet {
 public:
  constexpr StateSet() = default;
  template <typename Enum>
  static constexpr StateSet Of(std::initializer_list<Enum> states) {
    StateSet s;
    for (Enum e : states) s.bits_ |= uint64_t{1} << static_cast<uint32_t>(e);
    return s;
  }
  static constexpr StateSet All() { StateSet s; s.bits_ = ~uint64_t{0}; return s; }
  constexpr bool Contains(uint32_t code) const { return code < 64 && ((bits_ >> code) & 1u) != 0; }
  constexpr uint64_t bits() const { return bits_; }

 private:
  uint64_t bits_ = 0;
};

// Seed 000 section 3.1: keep "unambiguous" and "stationary candidates".
constexpr StateSet Seed000AmbigKeepSet() {
  return StateSet::Of({ClusterAmbigState::kUnambiguous, ClusterAmbigState::kStationaryCandidates});
}

// Seed 000 section 3.1: keep "valid", "valid cluster with low RCS", "valid cluster but no local maximum" and
// "valid cluster with high multi-target probability".
constexpr StateSet Seed000InvalidKeepSet() {
  return StateSet::Of({ClusterInvalidState::kValid, ClusterInvalidState::kValidLowRcs,
                       ClusterInvalidState::kValidNoLocalMaximum,
                       ClusterInvalidState::kValidHighMultiTargetProbability});
}

}  // namespace ars408
}  // namespace fleetslam
