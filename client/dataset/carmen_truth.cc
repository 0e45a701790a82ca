#include "client/dataset/carmen_truth.h"

#include <algorithm>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "core/common/time.h"
#include "core/eval/trajectory_metrics.h"

namespace fleetslam {
namespace {

using nlohmann::json;

json PoseRow(const StampedPose2d& p) {
  return {p.stamp_ns, p.T_world_vehicle.x_m(), p.T_world_vehicle.y_m(), p.T_world_vehicle.yaw_rad()};
}

}  // namespace

std::vector<StampedPose2d> CarmenReferenceTrajectory(const CarmenVehicleConversion& vehicle) {
  std::vector<StampedPose2d> out;
  out.reserve(vehicle.reference.size());
  for (const CarmenReferencePose& p : vehicle.reference) {
    out.push_back({p.stamp_ns, Rigid2d({p.x_m, p.y_m}, p.theta_rad)});
  }
  return out;
}

std::vector<CarmenRelativePoses> CarmenRelativePoseTracks(const CarmenConversion& conversion) {
  std::map<std::string, std::vector<StampedPose2d>> trajectories;  // in vehicle-id order
  for (const CarmenVehicleConversion& v : conversion.vehicles) {
    trajectories[v.vehicle_id] = CarmenReferenceTrajectory(v);
  }
  std::vector<CarmenRelativePoses> out;
  // Scans are seconds apart: b is interpolated between its scans whatever the gap.
  const double any_gap_s = std::numeric_limits<double>::infinity();
  for (auto a = trajectories.begin(); a != trajectories.end(); ++a) {
    for (auto b = std::next(a); b != trajectories.end(); ++b) {
      CarmenRelativePoses track{a->first, b->first, {}};
      for (const StampedPose2d& pa : a->second) {
        if (const auto pb = InterpolatePose(b->second, pa.stamp_ns, any_gap_s)) {
          track.T_a_b.push_back({pa.stamp_ns, pa.T_world_vehicle.inverse() * *pb});
        }
      }
      out.push_back(std::move(track));
    }
  }
  return out;
}

std::string FormatCarmenTruth(const CarmenConversion& conversion, const std::string& scenario, uint64_t seed) {
  int64_t first_ns = std::numeric_limits<int64_t>::max(), last_ns = std::numeric_limits<int64_t>::min();
  json vehicles = json::object();
  for (const CarmenVehicleConversion& v : conversion.vehicles) {
    json poses = json::array();
    for (const StampedPose2d& p : CarmenReferenceTrajectory(v)) {
      poses.push_back(PoseRow(p));
      first_ns = std::min(first_ns, p.stamp_ns);
      last_ns = std::max(last_ns, p.stamp_ns);
    }
    vehicles[v.vehicle_id] = {{"poses", std::move(poses)}, {"gnss", false}, {"length_m", kCarmenRobotLengthM},
                              {"width_m", kCarmenRobotWidthM}, {"center_offset_m", 0.0}};
  }
  json relative = json::array();
  for (const CarmenRelativePoses& r : CarmenRelativePoseTracks(conversion)) {
    json poses = json::array();
    for (const StampedPose2d& p : r.T_a_b) poses.push_back(PoseRow(p));
    relative.push_back({{"vehicle_a", r.vehicle_a}, {"vehicle_b", r.vehicle_b}, {"poses", std::move(poses)}});
  }
  const double duration_s = last_ns >= first_ns ? NanosToSeconds(last_ns - first_ns) : 0.0;
  const json j = {{"scenario", scenario}, {"seed", seed}, {"duration_s", duration_s}, {"vehicles", std::move(vehicles)},
                  {"relative_poses", std::move(relative)}};
  return j.dump() + "\n";
}

}  // namespace fleetslam
