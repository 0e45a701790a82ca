// Ground-truth helpers for evaluations over NuScenesGroundTruth (never inputs to estimators).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/common/status.h"
#include "core/dataset/nuscenes_reader.h"
#include "core/radar/ego_velocity.h"
#include "core/transform/rigid2.h"

namespace fleetslam {

// Planar pose T_global_vehicle at `stamp_ns`, interpolated between the time-ordered `poses` (linear in
// position, shortest arc in yaw). OUT_OF_RANGE outside their time span.
StatusOr<Rigid2d> InterpolatePose2d(const std::vector<NuScenesEgoPose>& poses, int64_t stamp_ns);

// Velocity of the vehicle origin in the vehicle frame at `stamp_ns` and the yaw rate, by central finite
// differences of the interpolated poses at stamp +- half_window_s.
StatusOr<EgoVelocity> FiniteDifferenceEgoVelocity(const std::vector<NuScenesEgoPose>& poses, int64_t stamp_ns,
                                                  double half_window_s);

// True when `point_global_m` lies in the box's footprint grown by `margin_m` on every side, the box moved
// from its own time by velocity * (stamp_ns - box.stamp_ns) (not moved when its velocity is unknown).
bool BoxFootprintContains(const NuScenesBox& box, const Eigen::Vector2d& point_global_m, int64_t stamp_ns,
                          double margin_m);

}  // namespace fleetslam
