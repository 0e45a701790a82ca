// ccrb: Euro NCAP's car-to-car rear braking test (AEB C2C test protocol, CCRb: the car under test and the target
// both at 50 km/h, the target braking at 2 or 6 m/s^2 from 12 or 40 m headway) with a third car between them, so
// that the braking target is hidden from the ego's radars: seed 001 section 5.5.1's see-through situation on a
// standard test.
//
// Where Euro NCAP is silent (it has two cars), this scenario decides:
// - headway_m is the bumper-to-bumper gap between consecutive cars: the ego follows the middle car at the
//   protocol's headway, the middle car follows the target at the same headway.
// - The target brakes at brake_s (after the GNSS alignment's 80 m baseline) at decel_mps2 to a standstill.
// - The middle car's driver brakes reaction_s later (a human reaction time, default 1 s) at decel_mps2, or harder
//   if that is needed to stop kStopGapM behind the target (at 12 m headway the 1 s of reaction alone covers
//   13.9 m at 50 km/h, so the same deceleration would not do); more than kMaxDecelMps2 is an error.
// - The ego keeps its speed, like a driver who has not reacted (the protocol's FCW case): the drive ends when its
//   bumper reaches the middle car's.
// - All three have the default radar rig and GNSS, so all three are in one map frame, and the middle car hides
//   the target from every radar of the ego (the target sits straight behind it in the same lane).
// A straight 7 m road with curbs and light posts, right-hand traffic; three cars come the other way in the
// other lane (oncoming traffic next to the corridor) while the target brakes.
#include <cmath>
#include <string>

#include "tools/sim/default_rig.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/scenarios/catalog.h"

namespace fleetslam::sim::scenarios {
namespace {

using Eigen::Vector2d;

constexpr double kLaneOffsetM = 1.75;
constexpr double kStopGapM = 2.0;       // the middle car stops at least this far behind the target
constexpr double kMaxDecelMps2 = 10.0;  // about 1 g: what tyres give on dry asphalt
constexpr double kEgoStartM = 50.0;

// Speed samples: `speed_mps` until `brake_s`, then `decel_mps2` to a standstill, standing to `end_s`.
SpeedProfile BrakeToStop(double speed_mps, double brake_s, double decel_mps2, double end_s) {
  const double stop_s = brake_s + speed_mps / decel_mps2;
  const double s_brake_m = speed_mps * brake_s, s_stop_m = s_brake_m + speed_mps * speed_mps / (2.0 * decel_mps2);
  return SpeedProfile::FromSamples({{0.0, 0.0, speed_mps},
                                    {brake_s, s_brake_m, speed_mps},
                                    {stop_s, s_stop_m, 0.0},
                                    {std::max(end_s, stop_s + 1.0), s_stop_m, 0.0}});
}

}  // namespace

StatusOr<Scenario> Ccrb(ScenarioParams* params) {
  auto decel = params->Double("decel_mps2", 6.0, 0.5, kMaxDecelMps2);
  if (!decel.ok()) return decel.status();
  auto headway = params->Double("headway_m", 12.0, 2.0 * kStopGapM, 200.0);
  if (!headway.ok()) return headway.status();
  auto speed_kmh = params->Double("speed_kmh", 50.0, 10.0, 130.0);
  if (!speed_kmh.ok()) return speed_kmh.status();
  auto reaction = params->Double("reaction_s", 1.0, 0.0, 3.0);
  if (!reaction.ok()) return reaction.status();
  auto brake = params->Double("brake_s", 20.0, 10.0, 120.0);
  if (!brake.ok()) return brake.status();
  const double v = *speed_kmh / 3.6, a = *decel, h = *headway, t_b = *brake, t_r = *reaction;

  // The middle car stops where it must: v t_r + v^2 / (2 a_m) <= h - kStopGapM + v^2 / (2 a).
  const double room_m = h - kStopGapM + v * v / (2.0 * a) - v * t_r;
  const double a_middle = room_m > 0.0 ? std::max(a, v * v / (2.0 * room_m)) : kMaxDecelMps2 + 1.0;
  if (a_middle > kMaxDecelMps2) {
    return InvalidArgument("scenario ccrb: the middle car, braking reaction_s=" + std::to_string(t_r) +
                           " s after the target, cannot stop behind it within " + std::to_string(kMaxDecelMps2) +
                           " m/s^2 at headway_m=" + std::to_string(h) + "; lower reaction_s or raise headway_m");
  }

  SimVehicle ego = build::MakeConstantSpeedVehicle(DefaultCarRig("ccrb-ego"), Path(Rigid2d()), kEgoStartM, v);
  const double pitch_m = h + ego.length_m;  // rear axle to rear axle of consecutive cars
  const SpeedProfile middle_profile = BrakeToStop(v, t_b + t_r, a_middle, 0.0);
  // The drive ends when the ego's bumper reaches the middle car's: h + D_middle(t) - v t = 0.
  double end_s = t_b;
  while (h + middle_profile.DistanceAt(end_s) - v * end_s > 0.0) end_s += 0.01;

  Scenario s;
  s.name = "ccrb";
  s.description = "Euro NCAP CCRb with a third car hiding the braking target from the ego";
  s.duration_s = std::floor(end_s * 10.0) / 10.0;
  s.origin = GeodeticPoint{48.7758, 11.4000, 370.0};
  const double road_m = kEgoStartM + 2.0 * pitch_m + 2.0 * v * s.duration_s + 100.0;
  s.roads.push_back(StraightRoad({0.0, 0.0}, {road_m, 0.0}, 2.0 * 2.0 * kLaneOffsetM, "test track"));
  World& w = s.world;
  build::LayoutRandom random(2014);
  build::AddCurbs(s.roads, 0, &w);
  const Pole light{{0, 0}, 0.12, 5.0, ObjectKind::kLightPost};
  for (int side : {+1, -1}) build::AddPolesAlong(s.roads, 0, side, 1.0, 25.0, side > 0 ? 5.0 : 17.5, light, 1.0, &random, &w);
  build::AddBuildingsAlong(s.roads, 0, +1, 15.0, 30.0, 15.0, 20.0, 0.6, &random, &w);

  const Path ours = s.roads[0].centreline.Offset(-kLaneOffsetM);
  const Path theirs = s.roads[0].centreline.Reversed().Offset(-kLaneOffsetM);
  // Oncoming cars that meet the middle car 1.5 s before, 0.5 s and 2.5 s after brake_s (closing at 2 v).
  for (double dt_s : {-1.5, 0.5, 2.5}) {
    const double along_m = kEgoStartM + pitch_m + 2.0 * v * (t_b + dt_s);  // at t = 0, along our direction
    if (along_m < road_m) s.movers.push_back(build::MakeMover("car", theirs, road_m - along_m, v));
  }

  ego.path = ours;
  SimVehicle middle = build::MakeConstantSpeedVehicle(DefaultCarRig("ccrb-middle"), ours, kEgoStartM + pitch_m, v);
  middle.profile = middle_profile;
  SimVehicle target = build::MakeConstantSpeedVehicle(DefaultCarRig("ccrb-target"), ours, kEgoStartM + 2.0 * pitch_m, v);
  target.profile = BrakeToStop(v, t_b, a, s.duration_s);
  s.vehicles = {target, middle, ego};
  return s;
}

}  // namespace fleetslam::sim::scenarios
