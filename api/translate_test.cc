#include "api/translate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/sensor/test_rigs.h"

namespace fleetslam {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

// Every field of `message`, recursively, differs from its default: a proto field that ToProto forgets to set
// fails here. Numeric leaves go into `values` (value -> field), where a value seen twice fails too: with
// distinct inputs, one counter translated into two fields (or two into one) shows. Repeated fields must be
// named in `repeated` with their expected size; repeated doubles are leaves of their own.
void ExpectEveryFieldSetOnce(const Message& message, const std::string& path, std::map<double, std::string>* values,
                             const std::map<std::string, int>& repeated = {{"merge.covariance", 9}}) {
  const auto* descriptor = message.GetDescriptor();
  const auto* reflection = message.GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* field = descriptor->field(i);
    const std::string name = path + field->name();
    if (field->is_repeated()) {
      const auto expected = repeated.find(name);
      ASSERT_NE(expected, repeated.end()) << name << ": a repeated field needs its own check";
      ASSERT_EQ(reflection->FieldSize(message, field), expected->second) << name;
      if (field->cpp_type() != FieldDescriptor::CPPTYPE_DOUBLE) continue;
      for (int k = 0; k < expected->second; ++k) {
        const auto [seen, inserted] = values->emplace(reflection->GetRepeatedDouble(message, field, k), name);
        EXPECT_TRUE(inserted) << name << "[" << k << "] has the value of " << seen->second;
      }
      continue;
    }
    EXPECT_TRUE(reflection->HasField(message, field)) << name << " is not set";
    double value = 0.0;
    switch (field->cpp_type()) {
      case FieldDescriptor::CPPTYPE_MESSAGE:
        ExpectEveryFieldSetOnce(reflection->GetMessage(message, field), name + ".", values);
        continue;
      case FieldDescriptor::CPPTYPE_UINT64: value = static_cast<double>(reflection->GetUInt64(message, field)); break;
      case FieldDescriptor::CPPTYPE_UINT32: value = reflection->GetUInt32(message, field); break;
      case FieldDescriptor::CPPTYPE_DOUBLE: value = reflection->GetDouble(message, field); break;
      default: continue;  // bool, enum, string: set is all there is to check
    }
    const auto [seen, inserted] = values->emplace(value, name);
    EXPECT_TRUE(inserted) << name << " has the value of " << seen->second;
  }
}

// A status whose every field is set, each number distinct (1, 2, 3, ...).
VehicleStatusInfo FullVehicleStatus() {
  double next = 1.0;
  const auto n = [&next] { return static_cast<uint64_t>(next++); };
  VehicleStatusInfo info;
  info.vehicle = testing::TestVehicle("car-7");
  info.vehicle.map_id = "city";
  info.vehicle.mode = SessionMode::kLocalization;
  info.finished = info.streaming = info.optimized = info.restored = true;
  info.world_alignment = "gnss";
  info.counters = {n(), n(), n(), n(), n()};
  info.scans_processed = n();
  info.detections_inserted = n();
  info.queue_depth = n();
  info.distance_travelled_m = next++ + 0.5;
  TrajectoryBuilderCounters& b = info.builder;
  b.scans = n(); b.cycles = n(); b.cycles_with_ego_velocity = n(); b.detections_in = n();
  b.detections_rejected = n(); b.detections_static = n(); b.detections_dynamic = n();
  b.detections_unclassified = n(); b.detections_inserted = n(); b.wheel_speeds = n(); b.imus = n();
  b.gnss_fixes = n(); b.point_clouds = n(); b.ekf_refused = n(); b.ekf_gated = n(); b.detections_held_back = n();
  info.boundaries = {n(), n(), n(), n(), n()};
  TrajectoryGraphCounters g;
  g.nodes = n(); g.submaps = n(); g.optimizations = n(); g.loop_searches = n(); g.loop_candidates_matched = n();
  g.loop_closures_added = n(); g.map_searches = n(); g.map_matches_added = n(); g.matchers_built = n();
  g.gnss_priors = n(); g.odometry_fallbacks = n(); g.nodes_rejected = n();
  g.last_optimization_wall_s = next++ + 0.25;
  g.last_loop_search_wall_s = next++ + 0.25;
  g.loop_closures_inconsistent = n();
  g.loop_closures_downweighted = n();
  g.peer_submaps = n(); g.fleet_searches = n(); g.fleet_closures_added = n();
  g.max_closure_correction_m = next++ + 0.25;
  g.max_closure_correction_rad = next++ + 0.25;
  info.pose_graph = g;
  LocalSlamCounters& l = info.local_slam;
  l.scans = n(); l.matched = n(); l.rejected = n(); l.too_few_points = n(); l.recovered = n();
  l.mean_match_probability = next++ + 0.125;
  l.min_match_probability = next++ + 0.125;
  info.point_cloud_map = {n(), n(), n(), n()};
  MergeStatusInfo& m = info.merge;
  m.frame = "map";
  m.method = "place_recognition";
  m.merged_at_data_s = next++ + 0.5;
  auto pose = [&next] {
    const double x = next++ + 0.5, y = next++ + 0.5, yaw = (next++) * 1e-3;
    return Rigid2d({x, y}, yaw);
  };
  m.T_map_frame = pose();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.covariance(r, c) = next++ + 0.75;
  }
  m.attempts = 1000;  // the mean is total / attempts: both distinct from every other value
  m.total_attempt_ms = 1000.0 * (next++ + 0.375);
  m.candidates = n();
  m.max_attempt_ms = next++ + 0.625;
  m.last_rejection = "none";
  m.matched_vehicle_id = "car-1";
  m.search_score = (next++) * 1e-3 + 0.0001;
  m.icp_inlier_fraction = (next++) * 1e-3 + 0.0002;
  m.T_map_frame_search = pose();
  m.T_map_frame_icp = pose();
  m.agreeing_matches = n();
  return info;
}

TEST(TranslateTest, VehicleStatusCarriesEveryCounterOnce) {
  const VehicleStatusInfo info = FullVehicleStatus();
  const v1::VehicleStatus v = ToProto(info);
  std::map<double, std::string> values;
  ExpectEveryFieldSetOnce(v, "", &values);
  // numbers: 5 session + 4 vehicle + 16 front end + 7 local SLAM + 5 boundary + 18 graph + 4 clouds + 26 merge
  EXPECT_EQ(values.size(), 88u);
  EXPECT_DOUBLE_EQ(v.merge().mean_attempt_ms(), info.merge.total_attempt_ms / 1000.0);
  EXPECT_EQ(v.merge().method(), "place_recognition");
  EXPECT_EQ(v.mode(), v1::SESSION_MODE_LOCALIZATION);
  EXPECT_EQ(v.world_alignment(), "gnss");
  EXPECT_EQ(v.frontend().radar_cycles(), info.builder.cycles);
  EXPECT_EQ(v.frontend().scans(), info.builder.scans);
  EXPECT_EQ(v.scans_processed(), info.scans_processed);
  EXPECT_EQ(v.pose_graph().nodes_rejected(), info.pose_graph->nodes_rejected);
  EXPECT_EQ(v.pose_graph().odometry_fallbacks(), info.pose_graph->odometry_fallbacks);
  EXPECT_DOUBLE_EQ(v.pose_graph().last_loop_search_wall_s(), info.pose_graph->last_loop_search_wall_s);
  EXPECT_EQ(v.point_clouds().points_out_of_bounds(), info.point_cloud_map.points_out_of_bounds);
  EXPECT_EQ(v.boundaries().tracks_dropped(), info.boundaries.tracks_dropped);
  EXPECT_EQ(v.local_slam().too_few_points(), info.local_slam.too_few_points);
  EXPECT_DOUBLE_EQ(v.pose_graph().max_closure_correction_rad(), info.pose_graph->max_closure_correction_rad);

  VehicleStatusInfo without_graph = info;
  without_graph.pose_graph.reset();
  EXPECT_FALSE(ToProto(without_graph).has_pose_graph());  // the pose graph disabled
}

TEST(TranslateTest, MapStatusCarriesEveryField) {
  MapStatusInfo info;
  info.map_id = "city";
  info.origin = {48.1, 11.5, 520.0};
  info.resolution_m = 0.2;
  info.tiles = 7;
  info.memory_bytes = 8;
  info.extent = WorldRegion{-1.5, -2.5, 3.5, 4.5};
  info.rebuilds = 9;
  info.last_rebuild_wall_s = 0.75;
  info.octomap_nodes = 10;
  info.octomap_memory_bytes = 11;
  const v1::MapStatus m = ToProto(info);
  std::map<double, std::string> values;
  ExpectEveryFieldSetOnce(m, "", &values);
  EXPECT_EQ(m.memory_bytes(), 8u);
  EXPECT_EQ(m.rebuilds(), 9u);
  EXPECT_DOUBLE_EQ(m.last_rebuild_wall_s(), 0.75);
  info.extent.reset();
  EXPECT_FALSE(ToProto(info).has_extent());  // nothing mapped yet
}

TEST(TranslateTest, VehicleRoundTripsThroughProto) {
  auto v = testing::TestVehicle("truck-9");
  v.rig.radars[0].T_vehicle_sensor.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  const auto back = FromProto(ToProto(v));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->vehicle_id, "truck-9");
  EXPECT_EQ(back->map_id, kDefaultMapId);
  ASSERT_EQ(back->rig.radars.size(), 1u);
  EXPECT_TRUE(back->rig.radars[0].T_vehicle_sensor.isApprox(v.rig.radars[0].T_vehicle_sensor, 1e-12));
  EXPECT_EQ(back->rig.radars[0].model, RadarModel::kContinentalArs408);
}

TEST(TranslateTest, PointCloudMountsKeepTheirSyntheticScanOptions) {
  auto v = testing::TestVehicle("lidar-9");
  PointCloudMount plain;
  plain.sensor_id = "octomap-only";
  plain.max_range_m = 30.0;
  PointCloudMount tilted = plain;
  tilted.sensor_id = "tilted";
  tilted.T_vehicle_sensor.rotate(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()));
  SyntheticScanOptions o;
  o.window_scans = 25;
  o.insert_distance_m = 0.2;
  o.normal_radius_m = 0.4;
  o.max_abs_normal_z = 0.3;
  o.min_height_m = 0.25;
  o.max_height_m = 3.5;
  o.max_range_m = 40.0;
  o.angle_bins = 720;
  o.range_sigma_m = 0.15;
  tilted.synthetic_scan = o;
  v.rig.point_clouds = {plain, tilted};
  const auto back = FromProto(ToProto(v));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->rig.point_clouds.size(), 2u);
  EXPECT_FALSE(back->rig.point_clouds[0].synthetic_scan.has_value());
  ASSERT_TRUE(back->rig.point_clouds[1].synthetic_scan.has_value());
  EXPECT_TRUE(*back->rig.point_clouds[1].synthetic_scan == o);
  EXPECT_TRUE(back->rig.point_clouds[1].T_vehicle_sensor.isApprox(tilted.T_vehicle_sensor, 1e-12));
}

TEST(TranslateTest, RejectsNonUnitQuaternionAndUnknownModel) {
  v1::Vehicle p = ToProto(testing::TestVehicle());
  p.mutable_rig()->mutable_radars(0)->mutable_t_vehicle_sensor()->mutable_rotation()->set_w(2.0);
  const auto bad = FromProto(p);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("vehicle.rig.radars[0].T_vehicle_sensor.rotation"), std::string::npos);
  p = ToProto(testing::TestVehicle());
  p.mutable_rig()->mutable_radars(0)->set_model(static_cast<v1::RadarModel>(42));
  EXPECT_NE(FromProto(p).status().message().find("model: unknown value 42"), std::string::npos);
}

TEST(TranslateTest, SensorMessagesRoundTripAndEmptyPayloadIsRejected) {
  RadarDetection d;
  d.range_m = 12.5;
  d.azimuth_rad = -0.2;
  d.range_rate_mps = -4.0;
  Ars408Cluster a;
  a.ambig_state = 4;
  a.invalid_state = 0x0E;
  d.ars408 = a;
  const SensorMessage m{7, 123456789, RadarScan{"front", {d}}};
  const auto back = FromProto(ToProto(m));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->seq, 7u);
  const auto& scan = std::get<RadarScan>(back->payload);
  ASSERT_EQ(scan.detections.size(), 1u);
  EXPECT_DOUBLE_EQ(*scan.detections[0].range_rate_mps, -4.0);
  EXPECT_FALSE(scan.detections[0].elevation_rad.has_value());
  EXPECT_EQ(scan.detections[0].ars408->invalid_state, 0x0Eu);

  v1::SensorMessage empty;
  empty.set_seq(3);
  EXPECT_NE(FromProto(empty).status().message().find("payload"), std::string::npos);
  v1::SensorMessage cloud;
  cloud.mutable_point_cloud()->add_xyz_m(1.0f);
  EXPECT_NE(FromProto(cloud).status().message().find("multiple of 3"), std::string::npos);
}

TEST(TranslateTest, VehicleBoundaryKeepsSideEvidenceAndLocalDirection) {
  BoundaryEstimate e;
  e.track_id = 4;
  e.side = BoundarySideKind::kRight;
  e.points_world = {{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}};
  e.segment_confidence = {0.9, 0.3};
  e.mass = {0.7, 0.1, 0.2};
  e.lateral_distance_m = 3.5;
  e.measured = true;
  const v1::RoadBoundary b = ToProto(e);
  EXPECT_EQ(b.track_id(), 4u);
  EXPECT_EQ(b.side(), v1::BOUNDARY_SIDE_RIGHT);
  ASSERT_EQ(b.points_size(), 3);
  EXPECT_DOUBLE_EQ(b.points(0).yaw_rad(), 0.0);
  EXPECT_DOUBLE_EQ(b.points(1).yaw_rad(), M_PI / 2);  // the segment starting there
  EXPECT_DOUBLE_EQ(b.points(2).yaw_rad(), M_PI / 2);  // the last: the segment ending there
  ASSERT_EQ(b.segment_confidence_size(), 2);
  EXPECT_DOUBLE_EQ(b.segment_confidence(1), 0.3);
  EXPECT_DOUBLE_EQ(b.lateral_distance_m(), 3.5);
  EXPECT_DOUBLE_EQ(b.mass_boundary() + b.mass_not_boundary() + b.mass_unknown(), 1.0);
  EXPECT_TRUE(b.measured());
}

TEST(TranslateTest, FusedBoundarySegmentConfidenceIsTheWeakerVertexMean) {
  FusedBoundary f;
  f.id = 9;
  f.points_world = {{0.0, 0.0}, {0.0, -2.0}, {0.0, -4.0}};
  f.weight = {1.8, 0.6, 2.7};  // summed m(boundary)
  f.observations = {2, 1, 3};  // means 0.9, 0.6, 0.9
  f.mass = {0.8, 0.0, 0.2};
  f.vehicles = {"car-b", "car-a"};
  const v1::RoadBoundary b = ToProto(f);
  EXPECT_EQ(b.side(), v1::BOUNDARY_SIDE_UNSPECIFIED);
  EXPECT_EQ(b.track_id(), 9u);
  EXPECT_DOUBLE_EQ(b.points(0).yaw_rad(), -M_PI / 2);
  ASSERT_EQ(b.segment_confidence_size(), 2);
  EXPECT_NEAR(b.segment_confidence(0), 0.6, 1e-12);
  EXPECT_NEAR(b.segment_confidence(1), 0.6, 1e-12);
  ASSERT_EQ(b.vertex_observations_size(), 3);
  EXPECT_EQ(b.vertex_observations(2), 3u);
  ASSERT_EQ(b.vehicle_ids_size(), 2);
  EXPECT_EQ(b.vehicle_ids(0), "car-a");
  EXPECT_DOUBLE_EQ(b.lateral_distance_m(), 0.0);
}

MergedObject FullMergedObject() {
  MergedObject o;
  o.source_vehicle_id = "car-2";
  o.object_id = 3;
  o.is_vehicle = true;
  o.observed_stamp_ns = 4;
  o.age_s = 5.5;
  o.T_ego_object = Rigid2d({6.5, 7.5}, 0.008);
  o.velocity_ego_mps = {9.5, 10.5};
  o.length_m = 11.5;
  o.width_m = 12.5;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) o.covariance_ego(r, c) = 100.0 + 4 * r + c;
  }
  o.also_seen_by = {"car-1", "car-3"};
  o.seen_by_ego = true;
  return o;
}

TEST(TranslateTest, MergedObjectCarriesEveryFieldWithItsCovarianceRowMajor) {
  const v1::MergedObject o = ToProto(FullMergedObject());
  std::map<double, std::string> values;
  ExpectEveryFieldSetOnce(o, "", &values, {{"covariance", 16}, {"also_seen_by", 2}});
  EXPECT_EQ(values.size(), 25u);  // 9 numbers (the int64 stamp is checked as set only) and the 16 of the covariance
  EXPECT_DOUBLE_EQ(o.covariance(1 * 4 + 2), 106.0);  // row 1, column 2
  EXPECT_EQ(o.also_seen_by(1), "car-3");
}

TEST(TranslateTest, CollisionWarningCarriesEveryFieldAndNoTimeToCollisionWhenNotClosing) {
  CollisionWarning w;
  w.object_index = 21;
  w.source_vehicle_id = "car-2";
  w.object_id = 22;
  w.gap_m = 23.5;
  w.closing_speed_mps = 24.5;
  w.time_to_collision_s = 25.5;
  w.safe_gap_m = 26.5;
  w.level = WarningLevel::kCaution;
  w.occluded_from_ego = true;
  v1::CollisionWarning p = ToProto(w);
  std::map<double, std::string> values;
  ExpectEveryFieldSetOnce(p, "", &values);
  EXPECT_EQ(values.size(), 6u);
  EXPECT_EQ(p.level(), v1::WARNING_LEVEL_CAUTION);
  EXPECT_DOUBLE_EQ(p.distance_m(), 23.5);
  EXPECT_EQ(p.seen_by_vehicle_id(), "car-2");
  w.time_to_collision_s.reset();
  w.level = WarningLevel::kNone;
  p = ToProto(w);
  EXPECT_FALSE(p.has_time_to_collision_s());
  EXPECT_EQ(p.level(), v1::WARNING_LEVEL_NONE);
}

TEST(TranslateTest, MergedViewCarriesItsPartsInOrder) {
  MergedView view;
  view.ego_vehicle_id = "car-1";
  view.map_id = "city";
  view.stamp_ns = 31;
  view.T_world_ego = Rigid2d({32.5, 33.5}, 0.034);
  view.ego_velocity_mps = {35.5, 36.5};
  view.ego_yaw_rate_radps = 0.375;
  view.radius_m = 37.5;
  view.grid.resolution_m = 0.25;
  view.grid.origin_x_m = view.grid.origin_y_m = -0.5;
  view.grid.width = view.grid.height = 2;
  view.grid.cells = {0, 100, kUnknownCell, 50};
  view.objects = {FullMergedObject(), FullMergedObject()};
  view.objects[1].object_id = 9;
  view.warnings.resize(1);
  view.warnings[0].object_index = 1;
  view.warnings[0].level = WarningLevel::kWarning;
  view.vehicles = {{"car-1", 41, 0.0, true, 1}, {"car-2", 42, 0.25, false, 2}};
  view.left_out = {{"car-3", LeftOutReason::kStale, "stale: 3.2 s old (horizon 1.0 s)"},
                   {"car-4", LeftOutReason::kNotInMapFrame, "x"}, {"car-5", LeftOutReason::kNoData, "y"},
                   {"car-6", LeftOutReason::kOutsideRadius, "z"}};
  view.stale_objects = 43;
  const v1::GetMergedViewResponse r = ToProto(view);
  EXPECT_EQ(r.map_id(), "city");
  EXPECT_EQ(r.stamp_ns(), 31);
  EXPECT_DOUBLE_EQ(r.t_world_ego().y_m(), 33.5);
  EXPECT_DOUBLE_EQ(r.ego_velocity_x_mps(), 35.5);
  EXPECT_DOUBLE_EQ(r.ego_velocity_y_mps(), 36.5);
  EXPECT_DOUBLE_EQ(r.ego_yaw_rate_radps(), 0.375);
  EXPECT_DOUBLE_EQ(r.radius_m(), 37.5);
  EXPECT_EQ(r.grid().cells(), std::string("\x00\x64\xff\x32", 4));
  EXPECT_DOUBLE_EQ(r.grid().origin_x_m(), -0.5);
  ASSERT_EQ(r.merged_objects_size(), 2);
  EXPECT_EQ(r.merged_objects(1).object_id(), 9u);
  ASSERT_EQ(r.warnings_size(), 1);
  EXPECT_EQ(r.warnings(0).object_index(), 1u);
  EXPECT_EQ(r.warnings(0).level(), v1::WARNING_LEVEL_WARNING);
  ASSERT_EQ(r.vehicles_size(), 2);
  EXPECT_EQ(r.vehicles(1).vehicle_id(), "car-2");
  EXPECT_EQ(r.vehicles(1).stamp_ns(), 42);
  EXPECT_DOUBLE_EQ(r.vehicles(1).age_s(), 0.25);
  EXPECT_TRUE(r.vehicles(0).grid_fused());
  EXPECT_EQ(r.vehicles(1).objects(), 2u);
  ASSERT_EQ(r.left_out_size(), 4);
  EXPECT_EQ(r.left_out(0).reason(), v1::LEFT_OUT_REASON_STALE);
  EXPECT_EQ(r.left_out(0).detail(), "stale: 3.2 s old (horizon 1.0 s)");
  EXPECT_EQ(r.left_out(1).reason(), v1::LEFT_OUT_REASON_NOT_IN_MAP_FRAME);
  EXPECT_EQ(r.left_out(2).reason(), v1::LEFT_OUT_REASON_NO_DATA);
  EXPECT_EQ(r.left_out(3).reason(), v1::LEFT_OUT_REASON_OUTSIDE_RADIUS);
  EXPECT_EQ(r.stale_objects(), 43u);
}

}  // namespace
}  // namespace fleetslam
