#include "core/dataset/recorded_drive.h"

#include <algorithm>
#include <cmath>

#include "core/common/time.h"

namespace fleetslam {

int64_t RelativeSecondsToStampNs(double t_s) {
  return kRelativeDriveEpochNs + static_cast<int64_t>(std::llround(t_s * kNanosPerSecond));
}

void SortByStamp(std::vector<RecordedMessage>* messages) {
  std::stable_sort(messages->begin(), messages->end(),
                   [](const RecordedMessage& a, const RecordedMessage& b) { return a.stamp_ns < b.stamp_ns; });
}

std::optional<Eigen::Isometry3d> InterpolateReference(const std::vector<ReferencePose>& reference, int64_t stamp_ns,
                                                      double max_gap_s) {
  if (reference.empty() || stamp_ns < reference.front().stamp_ns || stamp_ns > reference.back().stamp_ns) {
    return std::nullopt;
  }
  const auto after = std::lower_bound(reference.begin(), reference.end(), stamp_ns,
                                      [](const ReferencePose& p, int64_t t) { return p.stamp_ns < t; });
  if (after->stamp_ns == stamp_ns) return after->T_world_vehicle;
  const ReferencePose& b = *after;
  const ReferencePose& a = *(after - 1);
  if (NanosToSeconds(b.stamp_ns - a.stamp_ns) > max_gap_s) return std::nullopt;
  const double s = NanosToSeconds(stamp_ns - a.stamp_ns) / NanosToSeconds(b.stamp_ns - a.stamp_ns);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = (1.0 - s) * a.T_world_vehicle.translation() + s * b.T_world_vehicle.translation();
  T.linear() = Eigen::Quaterniond(a.T_world_vehicle.rotation())
                   .slerp(s, Eigen::Quaterniond(b.T_world_vehicle.rotation()))
                   .toRotationMatrix();
  return T;
}

}  // namespace fleetslam
