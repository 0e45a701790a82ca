#include "core/engine/collision_warning.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/math.h"
#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

constexpr double kFrontM = 3.7;  // rear axle to front bumper

// An object whose box (length along its heading) has its nearest point `gap_m` beyond the ego's front bumper,
// centred `y_m` to the left, moving at `speed_mps` along the ego's x axis.
MergedObject Ahead(double gap_m, double y_m, double speed_mps, double length_m = 4.6, double width_m = 1.8) {
  MergedObject o;
  o.source_vehicle_id = "b";
  o.object_id = 7;
  o.T_ego_object = Rigid2d({kFrontM + gap_m + 0.5 * length_m, y_m}, 0.0);
  o.velocity_ego_mps = {speed_mps, 0.0};
  o.length_m = length_m;
  o.width_m = width_m;
  return o;
}

TEST(CollisionWarningTest, OptionsNameTheirKeys) {
  testing::ExpectErrorsNameTheirKeys<CollisionWarningOptions>({
      FLEETSLAM_SPOIL(corridor_half_width_m, 0.0),
      FLEETSLAM_SPOIL(deceleration_mps2, -2.0),
      FLEETSLAM_SPOIL(driver_response_time_s, -0.1),
      FLEETSLAM_SPOIL(ttc_warning_s, 0.0),
      FLEETSLAM_SPOIL(ttc_caution_s, 1.5),  // below ttc_warning_s (2)
      FLEETSLAM_SPOIL(min_closing_speed_mps, -0.1),
      FLEETSLAM_SPOIL(oncoming_speed_mps, -1.0),
      FLEETSLAM_SPOIL(leader_max_distance_m, -1.0),
      FLEETSLAM_SPOIL(see_through_ttc_warning_s, 1.5),  // set, and below ttc_warning_s (2)
  });
}

// Seed 001 eq. 13 and 15 by hand: a stopped car 30 m ahead of an ego at 15 m/s: TTC = 30 / 15 = 2 s (not below
// the 2 s threshold), r = 15^2 / (2 * 2) + 15 * 1.0 = 71.25 m > 30 m: the distance criterion (eq. 14) warns.
TEST(CollisionWarningTest, AStoppedCarThirtyMetresAheadAtFifteenMetresPerSecond) {
  const auto w = AssessCollisions(15.0, 0.0, kFrontM, {Ahead(30.0, 0.0, 0.0)}, CollisionWarningOptions{});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_DOUBLE_EQ(w[0].gap_m, 30.0);
  EXPECT_DOUBLE_EQ(w[0].closing_speed_mps, 15.0);
  ASSERT_TRUE(w[0].time_to_collision_s.has_value());
  EXPECT_DOUBLE_EQ(*w[0].time_to_collision_s, 2.0);
  EXPECT_DOUBLE_EQ(w[0].safe_gap_m, 71.25);
  EXPECT_EQ(w[0].level, WarningLevel::kWarning);
  EXPECT_EQ(w[0].source_vehicle_id, "b");
  EXPECT_EQ(w[0].object_id, 7u);
  EXPECT_TRUE(w[0].occluded_from_ego);  // not seen by the ego's own radars
}

// Closing at 4 m/s from 10 m: TTC 2.5 s (caution: between 2 and 3 s); r = 16 / 4 + 4 T_rs. With T_rs = 1 s,
// r = 8 m < 10 m: caution only; with T_rs = 1.6 s, r = 10.4 m > 10 m: the gap criterion warns.
TEST(CollisionWarningTest, CautionBetweenTheThresholdsUntilTheSafeGapIsShort) {
  CollisionWarningOptions options;
  auto w = AssessCollisions(10.0, 0.0, kFrontM, {Ahead(10.0, 0.0, 6.0)}, options);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_DOUBLE_EQ(*w[0].time_to_collision_s, 2.5);
  EXPECT_DOUBLE_EQ(w[0].safe_gap_m, 8.0);
  EXPECT_EQ(w[0].level, WarningLevel::kCaution);
  options.driver_response_time_s = 1.6;
  w = AssessCollisions(10.0, 0.0, kFrontM, {Ahead(10.0, 0.0, 6.0)}, options);
  EXPECT_NEAR(w[0].safe_gap_m, 10.4, 1e-12);
  EXPECT_EQ(w[0].level, WarningLevel::kWarning);
  // gamma enters squared speed over twice the deceleration: at 4 m/s^2, r = 16 / 8 + 4 * 1.6 = 8.4 m.
  options.deceleration_mps2 = 4.0;
  w = AssessCollisions(10.0, 0.0, kFrontM, {Ahead(10.0, 0.0, 6.0)}, options);
  EXPECT_NEAR(w[0].safe_gap_m, 8.4, 1e-12);
  EXPECT_EQ(w[0].level, WarningLevel::kCaution);
}

TEST(CollisionWarningTest, SlowClosingFarAheadIsNoneAndRecedingHasNoTimeToCollision) {
  auto w = AssessCollisions(12.0, 0.0, kFrontM, {Ahead(40.0, 0.0, 10.0)}, CollisionWarningOptions{});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_DOUBLE_EQ(*w[0].time_to_collision_s, 20.0);
  EXPECT_DOUBLE_EQ(w[0].safe_gap_m, 3.0);  // 4 / 4 + 2
  EXPECT_EQ(w[0].level, WarningLevel::kNone);
  w = AssessCollisions(10.0, 0.0, kFrontM, {Ahead(5.0, 0.0, 15.0)}, CollisionWarningOptions{});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_FALSE(w[0].time_to_collision_s.has_value());
  EXPECT_DOUBLE_EQ(w[0].closing_speed_mps, -5.0);
  EXPECT_DOUBLE_EQ(w[0].safe_gap_m, 0.0);
  EXPECT_EQ(w[0].level, WarningLevel::kNone);
}

// The box must overlap |y| <= 1.5 m: a car 2.5 m left (its right side at 1.6 m) is outside, 2.3 m left (1.4 m)
// inside; a car across the road (heading 90 deg) 2.5 m left reaches to 0.2 m; behind the bumper never counts.
TEST(CollisionWarningTest, TheCorridorIsTheBandAheadOverlappedByTheBox) {
  MergedObject across = Ahead(20.0, 2.5, 0.0);
  across.T_ego_object = Rigid2d({kFrontM + 20.0 + 0.9, 2.5}, 0.5 * kPi);
  MergedObject behind = Ahead(0.0, 0.0, 0.0);
  behind.T_ego_object = Rigid2d({-8.0, 0.0}, 0.0);
  const auto w = AssessCollisions(10.0, 0.0, kFrontM, {Ahead(20.0, 2.5, 0.0), Ahead(21.0, 2.3, 0.0), across, behind},
                                  CollisionWarningOptions{});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].object_index, 2u);  // the crossing car: gap 20 m (its side at 20.0), sooner than 21 m
  EXPECT_NEAR(w[0].gap_m, 20.0, 1e-9);
  EXPECT_EQ(w[1].object_index, 1u);
  EXPECT_NEAR(w[1].gap_m, 21.0, 1e-9);
}

// A left bend of 50 m radius (10 m/s at 0.2 rad/s): a stopped car on the ego's path 30 m round the bend is 28.2 m
// ahead and 8.7 m to the left in the ego frame: outside a straight corridor, 30 - 3.7 - 2.3 = 24 m ahead on the
// curved one. A car straight ahead, on the tangent, is off the curved path and out.
TEST(CollisionWarningTest, TheCorridorFollowsTheEgosTurn) {
  const double radius_m = 50.0, s_m = 30.0, theta = s_m / radius_m;
  MergedObject on_path = Ahead(0.0, 0.0, 0.0);
  on_path.T_ego_object = Rigid2d({radius_m * std::sin(theta), radius_m * (1.0 - std::cos(theta))}, theta);
  const MergedObject on_tangent = Ahead(25.0, 0.0, 0.0);
  const auto straight = AssessCollisions(10.0, 0.0, kFrontM, {on_path, on_tangent}, CollisionWarningOptions{});
  ASSERT_EQ(straight.size(), 1u);
  EXPECT_EQ(straight[0].object_index, 1u);
  const auto bend = AssessCollisions(10.0, 0.2, kFrontM, {on_path, on_tangent}, CollisionWarningOptions{});
  ASSERT_EQ(bend.size(), 1u);
  EXPECT_EQ(bend[0].object_index, 0u);
  EXPECT_NEAR(bend[0].gap_m, s_m - kFrontM - 2.3, 0.1);  // its inner rear corner, 0.9 m off the arc: 0.04 m less
  EXPECT_NEAR(bend[0].closing_speed_mps, 10.0, 1e-9);
  // Path coordinates: on the arc s is the arc length and l = 0; right turns mirror left ones.
  const Eigen::Vector2d pc = PathCoordinates(on_path.T_ego_object.translation(), 0.02);
  EXPECT_NEAR(pc.x(), s_m, 1e-9);
  EXPECT_NEAR(pc.y(), 0.0, 1e-9);
  // The right bend's point 30 m round it, moved 1 m along its left normal (sin, cos of the 0.6 rad turn).
  const Eigen::Vector2d right_arc(on_path.T_ego_object.x_m(), -on_path.T_ego_object.y_m());
  const Eigen::Vector2d mirrored =
      PathCoordinates(right_arc + Eigen::Vector2d(std::sin(theta), std::cos(theta)), -0.02);
  EXPECT_NEAR(mirrored.x(), s_m, 1e-9);
  EXPECT_NEAR(mirrored.y(), 1.0, 1e-9);
}

// Closing at 0.3 m/s from 40 m would be a TTC of 133 s: under min_closing_speed_mps it is not closing. A cyclist
// coming towards the ego at 4 m/s at the corridor's edge is oncoming traffic, not assessed; one coming at 0.5 m/s
// (within oncoming_speed_mps) is, closing at 10.5 m/s.
TEST(CollisionWarningTest, SlowClosingIsNotClosingAndOncomingTrafficIsNotAssessed) {
  auto w = AssessCollisions(10.0, 0.0, kFrontM, {Ahead(40.0, 0.0, 9.7)}, CollisionWarningOptions{});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NEAR(w[0].closing_speed_mps, 0.3, 1e-9);
  EXPECT_FALSE(w[0].time_to_collision_s.has_value());
  EXPECT_EQ(w[0].level, WarningLevel::kNone);
  EXPECT_TRUE(
      AssessCollisions(10.0, 0.0, kFrontM, {Ahead(8.0, -1.7, -4.0, 0.9, 0.5)}, CollisionWarningOptions{}).empty());
  w = AssessCollisions(10.0, 0.0, kFrontM, {Ahead(8.0, -1.7, -0.5, 0.9, 0.5)}, CollisionWarningOptions{});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NEAR(w[0].closing_speed_mps, 10.5, 1e-9);
  EXPECT_EQ(w[0].level, WarningLevel::kWarning);
}

TEST(CollisionWarningTest, SoonestFirstNotClosingLastAndTheEgosOwnSightIsNotOccluded) {
  MergedObject seen = Ahead(50.0, 0.0, 0.0);
  seen.seen_by_ego = true;
  const auto w = AssessCollisions(10.0, 0.0, kFrontM, {Ahead(5.0, 0.5, 20.0), seen, Ahead(12.0, -0.5, 5.0)},
                                  CollisionWarningOptions{});
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].object_index, 2u);  // 12 m at 5 m/s: 2.4 s
  EXPECT_EQ(w[1].object_index, 1u);  // 50 m at 10 m/s: 5 s
  EXPECT_FALSE(w[1].occluded_from_ego);
  EXPECT_EQ(w[2].object_index, 0u);  // receding
  // 2.4 s is above the warning threshold and r = 25 / 4 + 5 = 11.25 m is under the 12 m gap: caution.
  EXPECT_EQ(WarningLevelName(w[0].level), std::string("caution"));
}

// A fleet vehicle (placed by its own pose) at `T_ego_object` driving `speed_mps` along its heading.
MergedObject Vehicle(const std::string& id, const Rigid2d& T_ego_object, double speed_mps) {
  MergedObject o = Ahead(0.0, 0.0, 0.0);
  o.source_vehicle_id = id;
  o.object_id = 0;
  o.is_vehicle = true;
  o.T_ego_object = T_ego_object;
  o.velocity_ego_mps = speed_mps * Eigen::Vector2d(std::cos(T_ego_object.yaw_rad()), std::sin(T_ego_object.yaw_rad()));
  return o;
}

// The road runs straight for 20 m, then bends left at 50 m radius; a point `s_m` along it, `left_m` to its left.
Rigid2d OnRoad(double s_m, double left_m, double yaw_offset_rad = 0.0) {
  constexpr double kR = 50.0;
  if (s_m <= 20.0) return Rigid2d({s_m, left_m}, yaw_offset_rad);
  const double th = (s_m - 20.0) / kR;
  return Rigid2d({20.0 + (kR - left_m) * std::sin(th), kR - (kR - left_m) * std::cos(th)}, th + yaw_offset_rad);
}

// The convoy's case (seed 001 section 5.5.1): the ego on the straight, the car in front of it 6 m into the bend,
// the hidden car stopped 30 m into it, 8.75 m left of the ego's straight corridor. The corridor follows the leader
// string: the arc from the ego through the first leader's centre, then from it (at its own heading) through the
// hidden car's, whose bearing lies between the leader's heading and its own (a one-signed bend). Its centre is 50 m
// along the road from the ego's rear axle: the gap is 50 - 3.7 - 2.3 = 44 m. Oncoming traffic in the other lane
// and a car beside the hidden one in the next lane out are not in the corridor; without the string (the option at
// 0) the hidden car is not either.
TEST(CollisionWarningTest, TheCorridorFollowsTheLeaderStringRoundABend) {
  const MergedObject leader = Vehicle("middle", OnRoad(26.0, 0.0), 8.0);
  MergedObject hidden = Vehicle("front", OnRoad(50.0, 0.0), 0.0);
  const MergedObject beside = Vehicle("beside", OnRoad(50.0, -3.5), 0.0);
  const MergedObject oncoming = Vehicle("oncoming", OnRoad(40.0, 3.5, kPi), 8.0);
  const std::vector<MergedObject> objects{oncoming, beside, hidden, leader};
  const auto w = AssessCollisions(8.0, 0.0, kFrontM, objects, CollisionWarningOptions{});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].source_vehicle_id, "front");
  EXPECT_NEAR(w[0].gap_m, 44.0, 0.3);
  EXPECT_NEAR(w[0].closing_speed_mps, 8.0, 1e-9);
  EXPECT_NEAR(*w[0].time_to_collision_s, 44.0 / 8.0, 0.05);
  EXPECT_TRUE(w[0].occluded_from_ego);
  EXPECT_EQ(w[1].source_vehicle_id, "middle");
  EXPECT_NEAR(w[1].gap_m, 26.0 - kFrontM - 2.3, 0.15);  // its box turned 0.12 rad
  EXPECT_FALSE(w[1].time_to_collision_s.has_value());  // driving at the ego's speed
  CollisionWarningOptions no_string;
  no_string.leader_max_distance_m = 0.0;
  const auto own_turn = AssessCollisions(8.0, 0.0, kFrontM, objects, no_string);
  ASSERT_EQ(own_turn.size(), 1u);
  EXPECT_EQ(own_turn[0].source_vehicle_id, "middle");
  // A car already in the bend is followed without a leader between: the ego's own view of it is enough.
  const auto alone = AssessCollisions(8.0, 0.0, kFrontM, {hidden}, CollisionWarningOptions{});
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_NEAR(alone[0].gap_m, 44.0, 1.0);  // the arc from the ego through it cuts the bend's corner
  // Beyond leader_max_distance_m it is not.
  CollisionWarningOptions short_string;
  short_string.leader_max_distance_m = 40.0;
  EXPECT_TRUE(AssessCollisions(8.0, 0.0, kFrontM, {hidden}, short_string).empty());
}

// Seed 001 section 5.5.1's see-through threshold: a hidden car 40 m ahead closing at 4 m/s (TTC 10 s, r = 4 + 4 =
// 8 m) is NONE by eq. 13-15; with see_through_ttc_warning_s = 15 s it warns; the same car seen by the ego does not.
TEST(CollisionWarningTest, TheSeeThroughThresholdAppliesToHiddenObjectsOnly) {
  CollisionWarningOptions options;
  const MergedObject hidden = Ahead(40.0, 0.0, 6.0);
  MergedObject seen = hidden;
  seen.seen_by_ego = true;
  EXPECT_EQ(AssessCollisions(10.0, 0.0, kFrontM, {hidden}, options)[0].level, WarningLevel::kNone);
  options.see_through_ttc_warning_s = 15.0;
  EXPECT_EQ(AssessCollisions(10.0, 0.0, kFrontM, {hidden}, options)[0].level, WarningLevel::kWarning);
  EXPECT_EQ(AssessCollisions(10.0, 0.0, kFrontM, {seen}, options)[0].level, WarningLevel::kNone);
  options.see_through_ttc_warning_s = 9.0;
  EXPECT_EQ(AssessCollisions(10.0, 0.0, kFrontM, {hidden}, options)[0].level, WarningLevel::kNone);
}

// On a straight road a fleet car in the next lane is no leader: the stopped car ahead of it in its lane stays out
// of the ego's corridor (a lane change would have to be one), and so does an oncoming fleet car in the other lane
// with a car behind it.
TEST(CollisionWarningTest, TheStringDoesNotFollowIntoTheNextLane) {
  const std::vector<MergedObject> objects{Vehicle("next-lane", Rigid2d({20.0, 3.5}, 0.0), 8.0),
                                          Vehicle("stopped", Rigid2d({45.0, 3.5}, 0.0), 0.0),
                                          Vehicle("oncoming", Rigid2d({30.0, -3.5}, kPi), 8.0),
                                          Vehicle("behind-it", Rigid2d({45.0, -3.5}, kPi), 0.5)};
  EXPECT_TRUE(AssessCollisions(8.0, 0.0, kFrontM, objects, CollisionWarningOptions{}).empty());
  // The same stopped car in the ego's lane ahead of the next-lane car is in it.
  const auto w = AssessCollisions(8.0, 0.0, kFrontM,
                                  {objects[0], Vehicle("stopped", Rigid2d({45.0, 0.0}, 0.0), 0.0)},
                                  CollisionWarningOptions{});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].source_vehicle_id, "stopped");
}

}  // namespace
}  // namespace fleetslam
