#include "core/engine/merged_view.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/common/math.h"
#include "core/common/testing/invalid_options.h"
#include "core/common/time.h"

namespace fleetslam {
namespace {

constexpr double kNorth = 0.5 * kPi;

// A vehicle of the map at (x, y) heading `yaw`, its latest pose at t_s, driving `speed_mps` forward.
MergedViewSource Vehicle(const std::string& id, double x_m, double y_m, double yaw_rad, double t_s, double speed_mps) {
  MergedViewSource s;
  s.vehicle_id = id;
  s.frame = "map";
  VehicleSurroundings v;
  v.pose = {SecondsToNanos(t_s), Rigid2d({x_m, y_m}, yaw_rad)};
  v.motion.velocity_vehicle_mps = {speed_mps, 0.0};
  v.motion.velocity_covariance = Eigen::Vector2d(0.04, 0.01).asDiagonal();
  s.surroundings = v;
  return s;
}

// A tracked object at world (x, y) seen at t_s, moving with world velocity (vx, vy).
WorldObject Track(uint64_t id, double x_m, double y_m, double t_s, double vx_mps, double vy_mps) {
  WorldObject o;
  o.id = id;
  o.stamp_ns = SecondsToNanos(t_s);
  o.T_world_object = Rigid2d({x_m, y_m}, std::atan2(vy_mps, vx_mps));
  o.velocity_world_mps = {vx_mps, vy_mps};
  o.length_m = 4.0;
  o.width_m = 1.8;
  o.covariance_world = Eigen::Vector4d(0.3, 0.2, 0.5, 0.4).asDiagonal();
  o.num_detections = 3;
  return o;
}

const MergedObject* Find(const MergedView& view, const std::string& source, uint64_t object_id) {
  for (const MergedObject& o : view.objects) {
    if (o.source_vehicle_id == source && o.object_id == object_id) return &o;
  }
  return nullptr;
}

const LeftOutVehicle* LeftOut(const MergedView& view, const std::string& id) {
  for (const LeftOutVehicle& l : view.left_out) {
    if (l.vehicle_id == id) return &l;
  }
  return nullptr;
}

StatusOr<MergedView> Build(const MergedViewSource& ego, const std::vector<MergedViewSource>& others,
                           double radius_m = 100.0) {
  return BuildMergedView(ego, others, radius_m, MergedViewOptions{}, LiveGridOptions{});
}

TEST(MergedViewTest, OptionsNameTheirKeys) {
  testing::ExpectErrorsNameTheirKeys<MergedViewOptions>({
      FLEETSLAM_SPOIL(stale_horizon_s, 0.0),
      FLEETSLAM_SPOIL(max_radius_m, -1.0),
      FLEETSLAM_SPOIL(association_gate_m, -1.0),
      FLEETSLAM_SPOIL(acceleration_stddev_mps2, -1.0),
      FLEETSLAM_SPOIL(vehicle_position_stddev_m, -0.5),
      FLEETSLAM_SPOIL(vehicle_length_m, 0.0),
      FLEETSLAM_SPOIL(vehicle_width_m, 0.0),
      FLEETSLAM_SPOIL(vehicle_center_offset_m, std::nan("")),
      FLEETSLAM_SPOIL(warnings.ttc_warning_s, 0.0),
  });
}

TEST(MergedViewTest, TheRadiusAndTheEgosPlaceAreChecked) {
  const MergedViewSource ego = Vehicle("a", 0, 0, 0, 10.0, 10.0);
  for (const double bad : {0.0, -5.0, std::nan(""), 200.5}) {
    const auto view = Build(ego, {}, bad);
    EXPECT_EQ(view.status().code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_EQ(view.status().message().rfind("radius_m: must be", 0), 0u) << view.status().message();
  }
  EXPECT_NE(Build(ego, {}, 500.0).status().message().find("at most 200 m (engine.merged_view.max_radius_m)"),
            std::string::npos);
  EXPECT_TRUE(Build(ego, {}, 200.0).ok());

  MergedViewSource own = ego;
  own.frame = "own";
  const auto not_placed = Build(own, {});
  EXPECT_EQ(not_placed.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(not_placed.status().message().find("vehicle \"a\" is not in its map's frame (in its own frame"),
            std::string::npos)
      << not_placed.status().message();
  MergedViewSource nothing = ego;
  nothing.surroundings.reset();
  const auto no_pose = Build(nothing, {});
  EXPECT_EQ(no_pose.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(no_pose.status().message().find("has no pose yet"), std::string::npos);
}

// The ego at the origin heading north at t = 10 s; B 30 m ahead of it, its pose 0.2 s older, at 8 m/s: B's rear
// axle is predicted to 30 + 8 * 0.2 = 31.6 m, its box centre 1.4 m further: 33.0 m ahead, in the ego's axes.
TEST(MergedViewTest, AnotherVehicleIsAnObjectPredictedToTheEgosStamp) {
  const MergedViewSource ego = Vehicle("a", 0, 0, kNorth, 10.0, 10.0);
  const auto view = Build(ego, {Vehicle("b", 0, 30, kNorth, 9.8, 8.0)});
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  EXPECT_EQ(view->stamp_ns, SecondsToNanos(10.0));
  EXPECT_DOUBLE_EQ(view->ego_velocity_mps.x(), 10.0);
  ASSERT_EQ(view->objects.size(), 1u);
  const MergedObject& b = view->objects[0];
  EXPECT_EQ(b.source_vehicle_id, "b");
  EXPECT_TRUE(b.is_vehicle);
  EXPECT_EQ(b.object_id, 0u);
  EXPECT_NEAR(b.age_s, 0.2, 1e-9);
  EXPECT_NEAR(b.T_ego_object.x_m(), 33.0, 1e-9);
  EXPECT_NEAR(b.T_ego_object.y_m(), 0.0, 1e-9);
  EXPECT_NEAR(b.T_ego_object.yaw_rad(), 0.0, 1e-9);
  EXPECT_NEAR(b.velocity_ego_mps.x(), 8.0, 1e-9);
  EXPECT_DOUBLE_EQ(b.length_m, 4.6);
  EXPECT_FALSE(b.seen_by_ego);
  // Covariance: position 0.5^2 + dt^2 var(v) + q dt^4 / 4 with q = 9, dt = 0.2; velocity var(v) + q dt^2.
  EXPECT_NEAR(b.covariance_ego(0, 0), 0.25 + 0.04 * 0.04 + 9.0 * 0.0016 / 4.0, 1e-12);
  EXPECT_NEAR(b.covariance_ego(1, 1), 0.25 + 0.04 * 0.01 + 9.0 * 0.0016 / 4.0, 1e-12);
  EXPECT_NEAR(b.covariance_ego(2, 2), 0.04 + 9.0 * 0.04, 1e-12);
  EXPECT_NEAR(b.covariance_ego(0, 2), 0.2 * 0.04 + 9.0 * 0.008 / 2.0, 1e-12);
  ASSERT_EQ(view->vehicles.size(), 2u);
  EXPECT_EQ(view->vehicles[0].vehicle_id, "a");
  EXPECT_EQ(view->vehicles[1].vehicle_id, "b");
  EXPECT_NEAR(view->vehicles[1].age_s, 0.2, 1e-9);
  // B closes at 2 m/s from 33.0 - 2.3 - 3.7 = 27 m: TTC 13.5 s; occluded: no radar of A sees it.
  ASSERT_EQ(view->warnings.size(), 1u);
  EXPECT_NEAR(view->warnings[0].gap_m, 27.0, 1e-9);
  EXPECT_NEAR(*view->warnings[0].time_to_collision_s, 13.5, 1e-9);
  EXPECT_TRUE(view->warnings[0].occluded_from_ego);
}

// What only B sees (a car stopped 60 m ahead of the ego, hidden behind B) is in A's view with source B and its
// age; A's own track of B associates with B's pose, so B counts as seen by the ego; the stopped car warns.
TEST(MergedViewTest, WhatOnlyAnotherVehicleSeesIsInTheViewAndAssociatedTracksAreOne) {
  MergedViewSource ego = Vehicle("a", 0, 0, kNorth, 10.0, 15.0);
  ego.surroundings->objects = {Track(5, 0.1, 30.6, 9.95, 0.0, 8.0)};  // A's radar sees B's rear, 2 m from its centre
  MergedViewSource b = Vehicle("b", 0, 30, kNorth, 9.8, 8.0);
  b.surroundings->objects = {Track(42, 0.0, 60.0, 9.9, 0.0, 0.0)};
  const auto view = Build(ego, {b});
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  ASSERT_EQ(view->objects.size(), 2u);
  const MergedObject* hidden = Find(*view, "b", 42);
  ASSERT_NE(hidden, nullptr);
  EXPECT_NEAR(hidden->T_ego_object.x_m(), 60.0, 1e-9);
  EXPECT_NEAR(hidden->age_s, 0.1, 1e-9);
  EXPECT_FALSE(hidden->seen_by_ego);
  EXPECT_NEAR(hidden->covariance_ego(0, 0), 0.2 + 0.01 * 0.4 + 9.0 * 1e-4 / 4.0, 1e-12);  // world y is ego x
  const MergedObject* vehicle_b = Find(*view, "b", 0);
  ASSERT_NE(vehicle_b, nullptr);
  EXPECT_TRUE(vehicle_b->seen_by_ego);
  EXPECT_EQ(vehicle_b->also_seen_by, std::vector<std::string>{"a"});
  EXPECT_EQ(Find(*view, "a", 5), nullptr);  // one object, placed by B's own pose
  EXPECT_EQ(view->vehicles[0].objects, 1u);
  EXPECT_EQ(view->vehicles[1].objects, 1u);
  // The stopped car (its box across the ego's axis: heading east) has its side 0.9 m before its centre: gap
  // 60 - 0.9 - 3.7 = 55.4 m at 15 m/s, TTC 3.69 s, but r = 225 / 4 + 15 = 71.25 m > 55.4 m: warning (eq. 14).
  const CollisionWarning* w = nullptr;
  for (const auto& c : view->warnings) {
    if (c.object_id == 42) w = &c;
  }
  ASSERT_NE(w, nullptr);
  EXPECT_NEAR(w->gap_m, 55.4, 1e-9);
  EXPECT_NEAR(*w->time_to_collision_s, 55.4 / 15.0, 1e-9);
  EXPECT_EQ(w->level, WarningLevel::kWarning);
  EXPECT_TRUE(w->occluded_from_ego);
  EXPECT_EQ(w->source_vehicle_id, "b");
}

// Two vehicles see the same object: the fresher observation is kept, the other vehicle named; a vehicle's track
// of the ego is the ego (dropped); two vehicles side by side never associate.
TEST(MergedViewTest, TheFreshestObservationWinsAndTheEgoIsNotItsOwnObstacle) {
  MergedViewSource ego = Vehicle("a", 0, 0, 0.0, 10.0, 10.0);
  MergedViewSource b = Vehicle("b", 40, 0, 0.0, 10.0, 10.0);
  b.surroundings->objects = {Track(1, 70.0, 0.0, 9.7, 5.0, 0.0), Track(2, 1.0, 0.0, 9.9, 10.0, 0.0)};
  MergedViewSource c = Vehicle("c", 40, 2.5, 0.0, 10.0, 10.0);  // beside B, 2.5 m apart
  c.surroundings->objects = {Track(9, 71.0, 0.5, 9.9, 5.0, 0.0)};
  const auto view = Build(ego, {b, c});
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  ASSERT_EQ(view->objects.size(), 3u) << "b, c and the one car ahead of them";
  const MergedObject* car = Find(*view, "c", 9);
  ASSERT_NE(car, nullptr);
  EXPECT_EQ(car->also_seen_by, std::vector<std::string>{"b"});
  EXPECT_NEAR(car->T_ego_object.x_m(), 71.5, 1e-9);  // 71 + 5 * 0.1
  EXPECT_EQ(Find(*view, "b", 1), nullptr);
  EXPECT_EQ(Find(*view, "b", 2), nullptr) << "b's track of the ego";
  EXPECT_NE(Find(*view, "b", 0), nullptr);
  EXPECT_NE(Find(*view, "c", 0), nullptr);
  EXPECT_NEAR(view->objects[0].T_ego_object.x_m(), 41.4, 1e-9);  // nearest first: b
}

// Radars see a vehicle's near face. B's rear radar tracks the ego's front bumper: 3.1 m from the ego's box centre
// (beyond the 3 m gate by centres), 0.8 m from its box: it is the ego, dropped. With 12 m bodies, A's track of a
// bus's rear, 7 m from the bus's centre and 1 m from its box, is the bus.
TEST(MergedViewTest, TracksOfAVehicleAreGatedByItsBox) {
  MergedViewSource ego = Vehicle("a", 0, 0, 0.0, 10.0, 10.0);
  MergedViewSource b = Vehicle("b", 8.0, 0, 0.0, 10.0, 10.0);
  b.surroundings->objects = {Track(2, 4.5, 0.0, 10.0, 10.0, 0.0)};
  auto view = Build(ego, {b});
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  EXPECT_EQ(Find(*view, "b", 2), nullptr) << "b's track of the ego";
  EXPECT_EQ(view->objects.size(), 1u);

  MergedViewOptions options;
  options.vehicle_length_m = 12.0;
  options.vehicle_center_offset_m = 0.0;
  ego.surroundings->objects = {Track(1, 43.0, 0.0, 10.0, 10.0, 0.0)};
  view = BuildMergedView(ego, {Vehicle("bus", 50.0, 0, 0.0, 10.0, 10.0)}, 100.0, options, LiveGridOptions{});
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  EXPECT_EQ(Find(*view, "a", 1), nullptr) << "a's track of the bus";
  const MergedObject* the_bus = Find(*view, "bus", 0);
  ASSERT_NE(the_bus, nullptr);
  EXPECT_TRUE(the_bus->seen_by_ego);
  EXPECT_EQ(view->objects.size(), 1u);
}

TEST(MergedViewTest, VehiclesThatCannotBeMergedAreLeftOutSayingWhy) {
  MergedViewSource ego = Vehicle("a", 0, 0, 0.0, 10.0, 10.0);
  MergedViewSource own = Vehicle("c-own", 10, 0, 0.0, 10.0, 10.0);
  own.frame = "own";
  MergedViewSource pending = Vehicle("d-pending", 10, 0, 0.0, 10.0, 10.0);
  pending.frame = "pending";
  MergedViewSource restored;
  restored.vehicle_id = "e-restored";
  restored.frame = "map";
  restored.restored = true;
  MergedViewSource fresh = Vehicle("f-fresh", 20, 0, 0.0, 10.0, 10.0);
  fresh.surroundings->objects = {Track(3, 30, 0, 8.5, 0, 0), Track(4, 30, 10, 9.5, 0, 0)};  // 1.5 s, 0.5 s old
  const std::vector<MergedViewSource> others = {own,
                                                pending,
                                                restored,
                                                Vehicle("g-stale", 20, 0, 0.0, 6.8, 10.0),
                                                Vehicle("h-ahead", 20, 0, 0.0, 12.5, 10.0),
                                                Vehicle("i-far", 300, 0, 0.0, 10.0, 10.0),
                                                fresh};
  const auto view = Build(ego, others);
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  ASSERT_EQ(view->left_out.size(), 6u);
  const auto expect = [&](const std::string& id, LeftOutReason reason, const std::string& detail) {
    const LeftOutVehicle* l = LeftOut(*view, id);
    ASSERT_NE(l, nullptr) << id;
    EXPECT_EQ(l->reason, reason) << id;
    EXPECT_EQ(l->detail, detail) << id;
  };
  expect("c-own", LeftOutReason::kNotInMapFrame, "not in the map frame: in its own frame, not merged yet");
  expect("d-pending", LeftOutReason::kNotInMapFrame, "not in the map frame: pending, its world alignment is undecided");
  expect("e-restored", LeftOutReason::kNoData, "no live data: restored from a saved state");
  expect("g-stale", LeftOutReason::kStale, "stale: 3.2 s old (horizon 1.0 s)");
  expect("h-ahead", LeftOutReason::kStale, "stale: 2.5 s newer than the ego's latest data (horizon 1.0 s)");
  expect("i-far", LeftOutReason::kOutsideRadius, "outside radius: at (301.4, 0.0) m in the ego frame, beyond +-100 m");
  EXPECT_STREQ(LeftOutReasonName(LeftOutReason::kOutsideRadius), "outside_radius");
  // The fresh vehicle is merged, its 1.5 s old track left out and counted.
  EXPECT_EQ(view->stale_objects, 1u);
  EXPECT_NE(Find(*view, "f-fresh", 4), nullptr);
  EXPECT_EQ(Find(*view, "f-fresh", 3), nullptr);
  ASSERT_EQ(view->vehicles.size(), 2u);
}

// Each merged vehicle's live grid lands in the ego frame (here B's grid, kept in a frame 1 m east of the world's);
// a grid older than the horizon is not fused although its vehicle is.
TEST(MergedViewTest, TheGridFusesTheMergedVehiclesLiveGrids) {
  const auto window = [](int64_t min_x, double t_s, float l) {
    auto shared = std::make_shared<LiveGridWindow>();
    LiveGridWindow& w = *shared;
    w.resolution_m = 0.2;
    w.min = {min_x, 0};
    w.size_cells = 10;
    w.stamp_ns = SecondsToNanos(t_s);
    w.log_odds.assign(100, 0.0f);
    w.log_odds[0] = l;
    return std::shared_ptr<const LiveGridWindow>(shared);
  };
  MergedViewSource ego = Vehicle("a", 0, 0, 0.0, 10.0, 10.0);
  ego.surroundings->live_grid = window(50, 9.9, 2.0f);  // world cell (50, 0): x 10.0-10.2
  MergedViewSource b = Vehicle("b", 20, 0, 0.0, 10.0, 10.0);
  b.surroundings->live_grid = window(100, 9.9, -2.0f);  // its cell (100, 0) is world x 21.0-21.2
  b.surroundings->T_world_grid = Rigid2d({1.0, 0.0}, 0.0);
  MergedViewSource c = Vehicle("c", 20, 5, 0.0, 10.0, 10.0);
  c.surroundings->live_grid = window(50, 8.0, -2.0f);  // 2 s old
  const auto view = Build(ego, {b, c}, 50.0);
  ASSERT_TRUE(view.ok()) << view.status().ToString();
  const GridRaster& g = view->grid;
  ASSERT_EQ(g.width, 500u);
  const auto at = [&g](double x, double y) {
    return g.at(static_cast<uint32_t>((x - g.origin_x_m) / 0.2), static_cast<uint32_t>((y - g.origin_y_m) / 0.2));
  };
  EXPECT_EQ(at(10.1, 0.1), 88);  // the ego's 2.0; C's -2.0 there is too old
  EXPECT_EQ(at(21.1, 0.1), 12);
  EXPECT_EQ(at(20.1, 0.1), kUnknownCell);
  ASSERT_EQ(view->vehicles.size(), 3u);
  EXPECT_TRUE(view->vehicles[0].grid_fused);
  EXPECT_TRUE(view->vehicles[1].grid_fused);
  EXPECT_FALSE(view->vehicles[2].grid_fused);
}

}  // namespace
}  // namespace fleetslam
