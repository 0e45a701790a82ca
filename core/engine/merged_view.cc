#include "core/engine/merged_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include "core/common/option_checks.h"
#include "core/common/time.h"
#include "core/engine/merged_view_grid.h"

namespace fleetslam {
namespace {

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c);
  return buffer;
}

// A state (x, y, v_x, v_y) in the world at some stamp.
struct WorldState {
  Eigen::Vector2d position_m;
  Eigen::Vector2d velocity_mps;
  Eigen::Matrix4d covariance;
};

// Constant velocity over dt_s with white-noise acceleration q = sigma_a^2:
// F = [I dt I; 0 I], Q = q G G^T with G = [dt^2/2 I; dt I] (the tracker's model, object_tracker.h); dt may be
// negative (an observation after the ego's stamp is predicted back).
WorldState Predict(const WorldState& s, double dt_s, double acceleration_stddev_mps2) {
  WorldState out = s;
  out.position_m += s.velocity_mps * dt_s;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F.topRightCorner<2, 2>() = dt_s * Eigen::Matrix2d::Identity();
  const double q = acceleration_stddev_mps2 * acceleration_stddev_mps2, dt2 = dt_s * dt_s;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q.topLeftCorner<2, 2>() = 0.25 * dt2 * dt2 * q * Eigen::Matrix2d::Identity();
  Q.topRightCorner<2, 2>() = Q.bottomLeftCorner<2, 2>() = 0.5 * dt2 * dt_s * q * Eigen::Matrix2d::Identity();
  Q.bottomRightCorner<2, 2>() = dt2 * q * Eigen::Matrix2d::Identity();
  out.covariance = F * s.covariance * F.transpose() + Q;
  return out;
}

Eigen::Matrix4d Rotate(const Eigen::Matrix2d& R, const Eigen::Matrix4d& P) {
  Eigen::Matrix4d R4 = Eigen::Matrix4d::Zero();
  R4.topLeftCorner<2, 2>() = R4.bottomRightCorner<2, 2>() = R;
  return R4 * P * R4.transpose();
}

// The pieces of the view that need the ego: its stamp and frame.
class ViewBuilder {
 public:
  ViewBuilder(const VehicleSurroundings& ego, double radius_m, const MergedViewOptions& options)
      : t_e_ns_(ego.pose.stamp_ns),
        T_ego_world_(ego.pose.T_world_vehicle.inverse()),
        radius_m_(radius_m),
        options_(options) {}

  double AgeS(int64_t stamp_ns) const { return NanosToSeconds(t_e_ns_ - stamp_ns); }
  bool Stale(double age_s) const { return std::abs(age_s) > options_.stale_horizon_s; }
  bool Inside(const Eigen::Vector2d& p_ego_m) const {
    return std::abs(p_ego_m.x()) <= radius_m_ && std::abs(p_ego_m.y()) <= radius_m_;
  }

  // A world state observed at `stamp_ns`, predicted to the ego's stamp, in the ego's frame.
  MergedObject Place(const WorldState& s, double yaw_world_rad, int64_t stamp_ns) const {
    MergedObject o;
    o.observed_stamp_ns = stamp_ns;
    o.age_s = AgeS(stamp_ns);
    const WorldState p = Predict(s, o.age_s, options_.acceleration_stddev_mps2);
    const Eigen::Matrix2d R_ego_world = T_ego_world_.rotation();
    o.T_ego_object = T_ego_world_ * Rigid2d(p.position_m, yaw_world_rad);
    o.velocity_ego_mps = R_ego_world * p.velocity_mps;
    o.covariance_ego = Rotate(R_ego_world, p.covariance);
    return o;
  }

  // A vehicle as an object: its box centre, its EKF's velocity.
  MergedObject PlaceVehicle(const std::string& vehicle_id, const VehicleSurroundings& v) const {
    const Rigid2d& T = v.pose.T_world_vehicle;
    WorldState s;
    s.position_m = T * Eigen::Vector2d(options_.vehicle_center_offset_m, 0.0);
    s.velocity_mps = T.rotation() * v.motion.velocity_vehicle_mps;
    s.covariance.setZero();
    s.covariance.topLeftCorner<2, 2>() =
        options_.vehicle_position_stddev_m * options_.vehicle_position_stddev_m * Eigen::Matrix2d::Identity();
    s.covariance.bottomRightCorner<2, 2>() = T.rotation() * v.motion.velocity_covariance * T.rotation().transpose();
    MergedObject o = Place(s, T.yaw_rad(), v.pose.stamp_ns);
    o.source_vehicle_id = vehicle_id;
    o.is_vehicle = true;
    o.length_m = options_.vehicle_length_m;
    o.width_m = options_.vehicle_width_m;
    return o;
  }

  MergedObject PlaceTrack(const std::string& vehicle_id, const WorldObject& w) const {
    MergedObject o = Place({w.T_world_object.translation(), w.velocity_world_mps, w.covariance_world},
                           w.T_world_object.yaw_rad(), w.stamp_ns);
    o.source_vehicle_id = vehicle_id;
    o.object_id = w.id;
    o.length_m = w.length_m;
    o.width_m = w.width_m;
    return o;
  }

 private:
  const int64_t t_e_ns_;
  const Rigid2d T_ego_world_;
  const double radius_m_;
  const MergedViewOptions& options_;
};

// Why a vehicle other than the ego is not merged, before its position is looked at (nullopt: it can be).
std::optional<LeftOutVehicle> LeaveOut(const MergedViewSource& s, const ViewBuilder& view, double horizon_s) {
  if (s.frame != "map") {
    return LeftOutVehicle{s.vehicle_id, LeftOutReason::kNotInMapFrame,
                          s.frame == "own" ? "not in the map frame: in its own frame, not merged yet"
                                           : "not in the map frame: pending, its world alignment is undecided"};
  }
  if (!s.surroundings) {
    return LeftOutVehicle{
        s.vehicle_id, LeftOutReason::kNoData,
        s.restored ? "no live data: restored from a saved state" : "no live data: nothing processed yet"};
  }
  const double age_s = view.AgeS(s.surroundings->pose.stamp_ns);
  if (!view.Stale(age_s)) return std::nullopt;
  return LeftOutVehicle{
      s.vehicle_id, LeftOutReason::kStale,
      age_s > 0.0 ? Format("stale: %.1f s old (horizon %.1f s)", age_s, horizon_s)
                  : Format("stale: %.1f s newer than the ego's latest data (horizon %.1f s)", -age_s, horizon_s)};
}

// Greedy association (merged_view.h): candidates in priority order join the first kept object of another
// vehicle within the gate. Entry 0 of `kept` may be the ego itself (dropped afterwards).
struct Kept {
  MergedObject object;
  std::vector<std::string> sources;
};

// A track's distance to a vehicle's box (0 inside: radars see a vehicle's near face, metres from its centre), or
// between two tracks' centres.
double Distance(const MergedObject& kept, const MergedObject& track) {
  if (!kept.is_vehicle) return (kept.T_ego_object.translation() - track.T_ego_object.translation()).norm();
  const Eigen::Vector2d q = kept.T_ego_object.inverse() * track.T_ego_object.translation();
  return Eigen::Vector2d(std::max(0.0, std::abs(q.x()) - 0.5 * kept.length_m),
                         std::max(0.0, std::abs(q.y()) - 0.5 * kept.width_m))
      .norm();
}

void Associate(std::vector<MergedObject> candidates, const std::string& ego_id, double gate_m,
               std::vector<Kept>* kept) {
  std::stable_sort(candidates.begin(), candidates.end(), [](const MergedObject& a, const MergedObject& b) {
    if (a.is_vehicle != b.is_vehicle) return a.is_vehicle;
    return std::abs(a.age_s) < std::abs(b.age_s);
  });
  for (MergedObject& c : candidates) {
    Kept* best = nullptr;
    double best_m = gate_m;
    for (Kept& k : *kept) {
      if (c.is_vehicle && k.object.is_vehicle) continue;
      if (std::find(k.sources.begin(), k.sources.end(), c.source_vehicle_id) != k.sources.end()) continue;
      const double d = Distance(k.object, c);
      if (d <= best_m) best = &k, best_m = d;
    }
    if (best) {
      best->sources.push_back(c.source_vehicle_id);
      best->object.also_seen_by.push_back(c.source_vehicle_id);
      if (c.source_vehicle_id == ego_id) best->object.seen_by_ego = true;
      continue;
    }
    c.seen_by_ego = c.source_vehicle_id == ego_id;
    kept->push_back({c, {c.source_vehicle_id}});
  }
}

}  // namespace

const char* LeftOutReasonName(LeftOutReason reason) {
  switch (reason) {
    case LeftOutReason::kNotInMapFrame: return "not_in_map_frame";
    case LeftOutReason::kNoData: return "no_data";
    case LeftOutReason::kStale: return "stale";
    case LeftOutReason::kOutsideRadius: return "outside_radius";
  }
  return "no_data";
}

bool MergedViewOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("stale_horizon_s", stale_horizon_s)
      .Positive("max_radius_m", max_radius_m)
      .NonNegative("association_gate_m", association_gate_m)
      .NonNegative("acceleration_stddev_mps2", acceleration_stddev_mps2)
      .NonNegative("vehicle_position_stddev_m", vehicle_position_stddev_m)
      .Positive("vehicle_length_m", vehicle_length_m)
      .Positive("vehicle_width_m", vehicle_width_m)
      .Finite("vehicle_center_offset_m", vehicle_center_offset_m)
      .Member("warnings", warnings)
      .NonNegative("warning_interval_s", warning_interval_s)
      .Positive("warning_radius_m", warning_radius_m)
      .AtMost("warning_radius_m", warning_radius_m, "max_radius_m", max_radius_m)
      .ok();
}

Status CheckMergedViewRadius(double radius_m, const MergedViewOptions& options) {
  if (!std::isfinite(radius_m) || radius_m <= 0.0)
    return InvalidArgument(Format("radius_m: must be > 0, got %g", radius_m));
  if (radius_m > options.max_radius_m) {
    return InvalidArgument(Format("radius_m: must be at most %g m (engine.merged_view.max_radius_m), got %g",
                                  options.max_radius_m, radius_m));
  }
  return Status::Ok();
}

StatusOr<MergedView> BuildMergedView(const MergedViewSource& ego, const std::vector<MergedViewSource>& others,
                                     double radius_m, const MergedViewOptions& options, const LiveGridOptions& grid,
                                     MergedViewGrid grid_mode) {
  FLEETSLAM_RETURN_IF_ERROR(CheckMergedViewRadius(radius_m, options));
  const std::string who = "vehicle \"" + ego.vehicle_id + "\"";
  if (ego.frame != "map") {
    return FailedPrecondition(who + " is not in its map's frame (" +
                              (ego.frame == "own" ? "in its own frame, not merged yet"
                                                  : "pending: its world alignment "
                                                    "is undecided") +
                              "): a merged view is built in the ego's place in the map");
  }
  if (!ego.surroundings) {
    return FailedPrecondition(who + (ego.restored ? " was restored from a saved state: it has no live pose"
                                                  : " has no pose yet (nothing processed)"));
  }
  const VehicleSurroundings& e = *ego.surroundings;
  const ViewBuilder builder(e, radius_m, options);
  MergedView view;
  view.ego_vehicle_id = ego.vehicle_id;
  view.stamp_ns = e.pose.stamp_ns;
  view.T_world_ego = e.pose.T_world_vehicle;
  view.ego_velocity_mps = e.motion.velocity_vehicle_mps;
  view.ego_yaw_rate_radps = e.motion.yaw_rate_radps;
  view.radius_m = radius_m;

  std::vector<PlacedLiveGrid> grids;
  std::vector<MergedObject> candidates;
  // What one vehicle adds: its grid, its tracks and (not for the ego) itself.
  const auto add = [&](const MergedViewSource& s, std::optional<MergedObject> self) {
    const VehicleSurroundings& v = *s.surroundings;
    MergedVehicle m{s.vehicle_id, v.pose.stamp_ns, builder.AgeS(v.pose.stamp_ns), false, 0};
    if (grid_mode == MergedViewGrid::kFused && v.live_grid && v.live_grid->size_cells > 0 && !builder.Stale(builder.AgeS(v.live_grid->stamp_ns))) {
      grids.push_back({v.live_grid.get(), v.T_world_grid});
      m.grid_fused = true;
    }
    for (const WorldObject& w : v.objects) {
      if (builder.Stale(builder.AgeS(w.stamp_ns))) {
        ++view.stale_objects;
        continue;
      }
      MergedObject o = builder.PlaceTrack(s.vehicle_id, w);
      if (!builder.Inside(o.T_ego_object.translation())) continue;
      candidates.push_back(std::move(o));
      ++m.objects;
    }
    if (self) candidates.push_back(std::move(*self));
    view.vehicles.push_back(std::move(m));
  };
  add(ego, std::nullopt);
  for (const MergedViewSource& s : others) {
    if (auto out = LeaveOut(s, builder, options.stale_horizon_s)) {
      view.left_out.push_back(std::move(*out));
      continue;
    }
    MergedObject self = builder.PlaceVehicle(s.vehicle_id, *s.surroundings);
    const Eigen::Vector2d& p = self.T_ego_object.translation();
    if (!builder.Inside(p)) {
      view.left_out.push_back(
          {s.vehicle_id, LeftOutReason::kOutsideRadius,
           Format("outside radius: at (%.1f, %.1f) m in the ego frame, beyond +-%g m", p.x(), p.y(), radius_m)});
      continue;
    }
    add(s, std::move(self));
  }

  // The ego first among the kept objects, so that the others' tracks of it are dropped with it.
  std::vector<Kept> kept;
  kept.push_back({builder.PlaceVehicle(ego.vehicle_id, e), {ego.vehicle_id}});
  Associate(std::move(candidates), ego.vehicle_id, options.association_gate_m, &kept);
  for (std::size_t k = 1; k < kept.size(); ++k) view.objects.push_back(std::move(kept[k].object));
  std::stable_sort(view.objects.begin(), view.objects.end(), [](const MergedObject& a, const MergedObject& b) {
    return a.T_ego_object.translation().norm() < b.T_ego_object.translation().norm();
  });
  if (grid_mode == MergedViewGrid::kFused) view.grid = FuseLiveGrids(grids, e.pose.T_world_vehicle, radius_m, grid);
  view.warnings = AssessCollisions(view.ego_velocity_mps.x(), view.ego_yaw_rate_radps,
                                   options.vehicle_center_offset_m + 0.5 * options.vehicle_length_m, view.objects,
                                   options.warnings);
  return view;
}

}  // namespace fleetslam
