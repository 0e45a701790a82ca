// Every scenario builds, simulates valid messages for its rigs and has a complete truth; the scenario-specific
// promises (convoy gaps, no GNSS when crossing, realistic dimensions) hold; same seed, same log bytes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "api/translate.h"
#include "client/log_file.h"
#include "core/common/math.h"
#include "core/sensor/message_validation.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/radar_model.h"
#include "tools/sim/simulator.h"
#include "tools/sim/truth.h"

namespace fleetslam::sim {
namespace {

Scenario Make(const std::string& spec, double duration_s) {
  auto s = MakeScenario(spec);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  Scenario out = *s;
  if (duration_s > 0.0) out.duration_s = duration_s;
  return out;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("fleetslam_sim_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

// The log `fleetslam sim` writes (same header and records).
std::string WriteLog(const Scenario& s, const SimOutput& out, const std::string& path) {
  v1::LogHeader header;
  header.set_created_by("fleetslam sim");
  for (const auto& v : s.vehicles) *header.add_vehicles() = ToProto(v.vehicle);
  *header.mutable_geodetic_origin() = ToProto(s.origin);
  auto writer = LogWriter::Create(path, header);
  EXPECT_TRUE(writer.ok());
  v1::LogRecord record;
  for (const auto& r : out.records) {
    record.set_vehicle_id(r.vehicle_id);
    *record.mutable_message() = ToProto(r.message);
    EXPECT_TRUE((*writer)->Append(record).ok());
  }
  EXPECT_TRUE((*writer)->Close().ok());
  std::ifstream f(path, std::ios::binary);
  std::stringstream bytes;
  bytes << f.rdbuf();
  std::remove(path.c_str());
  return bytes.str();
}

class EveryScenarioTest : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenarioTest, BuildsRunsAndHasACompleteTruth) {
  const Scenario s = Make(GetParam(), 3.0);
  ASSERT_FALSE(s.vehicles.empty());
  ASSERT_FALSE(s.roads.empty()) << "every scenario has roads, so its truth has boundaries";
  const SimOutput out = Simulate(s, 1);
  std::map<std::string, const SensorRig*> rigs;
  for (const auto& v : s.vehicles) rigs[v.vehicle.vehicle_id] = &v.vehicle.rig;
  int64_t last = 0;
  std::map<std::string, std::size_t> scans;
  for (const auto& r : out.records) {
    const Status valid = ValidateSensorMessage(*rigs.at(r.vehicle_id), r.message, MessageLimits{});
    ASSERT_TRUE(valid.ok()) << r.vehicle_id << ": " << valid.ToString();
    EXPECT_GE(r.message.stamp_ns, last);
    last = r.message.stamp_ns;
    if (const auto* scan = std::get_if<RadarScan>(&r.message.payload)) {
      ++scans[r.vehicle_id];
      EXPECT_LE(scan->detections.size(), MaxDetectionsPerCycle(rigs.at(r.vehicle_id)->FindRadar(scan->sensor_id)->model));
    }
  }
  for (const auto& v : s.vehicles) EXPECT_GT(scans[v.vehicle.vehicle_id], 40u) << v.vehicle.vehicle_id;

  const Truth truth = MakeTruth(s, out, 1);
  EXPECT_GE(truth.road_boundaries.size(), 2u);
  // Physical boundaries and carriageway edges run for run, each with its road; the roads' centrelines as read.
  ASSERT_EQ(truth.carriageway_edges.size(), truth.road_boundaries.size());
  ASSERT_EQ(truth.road_boundary_roads.size(), truth.road_boundaries.size());
  ASSERT_EQ(truth.road_centrelines.size(), s.roads.size());
  for (std::size_t k = 0; k < truth.road_boundaries.size(); ++k) {
    ASSERT_LT(truth.road_boundary_roads[k], s.roads.size());
    ASSERT_EQ(truth.road_boundaries[k].size(), truth.carriageway_edges[k].size());
  }
  EXPECT_EQ(truth.poses.size(), s.vehicles.size());
  for (const auto& [id, poses] : truth.poses) EXPECT_EQ(poses.size(), 301u) << id;  // 100 Hz for 3 s
  EXPECT_EQ(truth.relative_poses.size(), s.vehicles.size() * (s.vehicles.size() - 1) / 2);
  EXPECT_EQ(truth.movers.size(), s.movers.size());
  const std::string path = TempPath(s.name + ".json");
  ASSERT_TRUE(WriteTruth(path, truth).ok());
  const auto back = ReadTruth(path);
  std::remove(path.c_str());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->road_boundaries.size(), truth.road_boundaries.size());
  EXPECT_EQ(back->road_boundary_roads, truth.road_boundary_roads);
  EXPECT_EQ(back->carriageway_edges.size(), truth.carriageway_edges.size());
  ASSERT_EQ(back->road_centrelines.size(), truth.road_centrelines.size());
  for (std::size_t i = 0; i < truth.road_centrelines.size(); ++i) {
    EXPECT_EQ(back->road_centrelines[i].name, s.roads[i].name);
    EXPECT_EQ(back->road_centrelines[i].width_m, s.roads[i].width_m);
    EXPECT_EQ(back->road_centrelines[i].centreline.size(), truth.road_centrelines[i].centreline.size());
  }
  EXPECT_EQ(back->world.walls.size(), s.world.walls.size());
  EXPECT_EQ(back->movers.size(), truth.movers.size());
  EXPECT_EQ(back->relative_poses.size(), truth.relative_poses.size());
}

std::vector<std::string> ScenarioNames() {
  std::vector<std::string> names;
  for (const auto& s : ListScenarios()) names.push_back(s.name);
  return names;
}
INSTANTIATE_TEST_SUITE_P(AllScenarios, EveryScenarioTest, ::testing::ValuesIn(ScenarioNames()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string n = param_info.param;
                           for (char& c : n) c = c == '-' ? '_' : c;
                           return n;
                         });

TEST(ScenarioListTest, HasEveryScenarioOfTheIssue) {
  const auto names = ScenarioNames();
  for (const char* n : {"demo-loop", "parking-lot", "urban-loop", "highway", "rural-bends", "convoy", "crossing"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

TEST(ScenarioDeterminismTest, SameSeedSameLogBytesOtherSeedOtherBytes) {
  const Scenario s = Make("urban-loop", 3.0);
  const std::string a = WriteLog(s, Simulate(s, 5), TempPath("a.log"));
  const std::string b = WriteLog(s, Simulate(s, 5), TempPath("b.log"));
  const std::string c = WriteLog(s, Simulate(s, 6), TempPath("c.log"));
  ASSERT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b) << "same seed, different bytes";
  EXPECT_FALSE(a == c);
  EXPECT_EQ(a.size() > 0, true);
}

TEST(ScenarioParamsTest, VehiclesAndOnly) {
  EXPECT_EQ(Make("urban-loop:vehicles=5", 0).vehicles.size(), 5u);
  const Scenario only = Make("urban-loop:vehicles=4,only=3", 0);
  ASSERT_EQ(only.vehicles.size(), 1u);
  EXPECT_EQ(only.vehicles[0].vehicle.vehicle_id, "urban-car-3");
  EXPECT_EQ(only.movers.size(), Make("urban-loop:vehicles=4", 0).movers.size() + 3);
  EXPECT_EQ(Make("convoy:only=convoy-2", 0).vehicles[0].vehicle.vehicle_id, "convoy-2");
  for (const char* bad : {"urban-loop:vehicles=0", "urban-loop:vehicles=x", "highway:vehicles=2", "urban-loop:only=9",
                          "urban-loop:vehicles", "nowhere"}) {
    EXPECT_FALSE(MakeScenario(bad).ok()) << bad;
  }
}

double Gap(const SimOutput& out, const std::string& a, const std::string& b, std::size_t i) {
  return (out.truth.at(a)[i].T_world_vehicle.translation() - out.truth.at(b)[i].T_world_vehicle.translation()).norm();
}

TEST(ConvoyTest, ThreeCarsFifteenToThirtyMetresApartAndTheyAllStop) {
  const Scenario s = Make("convoy", 90.0);
  ASSERT_EQ(s.vehicles.size(), 3u);
  const SimOutput out = Simulate(s, 1);
  for (std::size_t i = 0; i < out.truth.at("convoy-1").size(); i += 50) {
    const double t = 0.01 * static_cast<double>(i);
    const double g12 = Gap(out, "convoy-1", "convoy-2", i), g23 = Gap(out, "convoy-2", "convoy-3", i);
    if (t < 59.0) {  // cruising
      EXPECT_GT(g12, 15.0) << t;
      EXPECT_LT(g12, 30.0) << t;
      EXPECT_GT(g23, 15.0) << t;
      EXPECT_LT(g23, 30.0) << t;
    }
    EXPECT_GT(std::min(g12, g23), 6.0) << "bumpers stay apart at t = " << t;
  }
  for (const auto& v : s.vehicles) EXPECT_NEAR(v.SpeedAt(70.0), 0.0, 1e-9) << v.vehicle.vehicle_id;
  // The truth holds the relative poses of every pair.
  const Truth truth = MakeTruth(s, out, 1);
  ASSERT_EQ(truth.relative_poses.size(), 3u);
  const auto& r = truth.relative_poses[0];
  EXPECT_EQ(r.vehicle_a + "/" + r.vehicle_b, "convoy-1/convoy-2");
  EXPECT_NEAR(r.T_a_b[300].T_world_vehicle.translation().norm(), Gap(out, "convoy-1", "convoy-2", 3000), 1e-9);
  EXPECT_LT(r.T_a_b[300].T_world_vehicle.x_m(), -15.0);  // convoy-2 is behind convoy-1
}

// CCRb (docs/simulator.md): consecutive cars start headway_m apart bumper to bumper at speed_kmh; the target
// brakes at decel_mps2 at brake_s, the middle car stops behind it, and the drive ends as the ego reaches the
// middle car.
TEST(CcrbTest, HeadwaySpeedsBrakingAndTheEnd) {
  for (const double decel : {2.0, 6.0}) {
    for (const double headway : {12.0, 40.0}) {
      const std::string spec = "ccrb:decel_mps2=" + std::to_string(decel) + ",headway_m=" + std::to_string(headway);
      const Scenario s = Make(spec, 0);
      ASSERT_EQ(s.vehicles.size(), 3u) << spec;
      const SimVehicle &target = s.vehicles[0], &middle = s.vehicles[1], &ego = s.vehicles[2];
      EXPECT_EQ(ego.vehicle.vehicle_id, "ccrb-ego");
      const auto bumper_gap = [](const SimVehicle& front, const SimVehicle& back, double t) {
        return front.DistanceAt(t) - back.DistanceAt(t) - 0.5 * (front.length_m + back.length_m);
      };
      EXPECT_NEAR(bumper_gap(target, middle, 0.0), headway, 1e-9) << spec;
      EXPECT_NEAR(bumper_gap(middle, ego, 0.0), headway, 1e-9) << spec;
      for (const SimVehicle* v : {&target, &middle, &ego}) {
        EXPECT_NEAR(v->SpeedAt(19.9), 50.0 / 3.6, 1e-9) << spec;
        EXPECT_TRUE(v->gnss);
        EXPECT_EQ(v->vehicle.rig.radars.size(), DefaultCarRig("x").rig.radars.size());
      }
      EXPECT_NEAR(target.AccelerationAt(20.5), -decel, 1e-9) << spec;
      EXPECT_NEAR(middle.SpeedAt(20.9), 50.0 / 3.6, 1e-9) << spec;  // reacting 1 s later
      EXPECT_LE(middle.AccelerationAt(21.5), -decel + 1e-9) << spec;
      double min_gap = 1e9;
      for (double t = 0.0; t <= s.duration_s; t += 0.01) min_gap = std::min(min_gap, bumper_gap(target, middle, t));
      EXPECT_GE(min_gap, 2.0 - 1e-6) << spec;
      EXPECT_NEAR(ego.SpeedAt(s.duration_s), 50.0 / 3.6, 1e-9) << spec;  // the ego never reacts
      EXPECT_GT(bumper_gap(middle, ego, s.duration_s), 0.0) << spec;
      EXPECT_LT(bumper_gap(middle, ego, s.duration_s), 1.5) << spec;  // ends at 0.1 s before contact, 1.4 m
    }
  }
  for (const char* bad : {"ccrb:decel_mps2=0", "ccrb:headway_m=x", "ccrb:speed_kmh=200", "ccrb:headway_m=4,reaction_s=3",
                          "ccrb:decel=6"}) {
    const auto s = MakeScenario(bad);
    EXPECT_FALSE(s.ok()) << bad;
  }
  EXPECT_NE(MakeScenario("ccrb:headway_m=4,reaction_s=3").status().message().find("reaction_s"), std::string::npos);
  EXPECT_NE(MakeScenario("ccrb:decel_mps2=0").status().message().find("decel_mps2=0"), std::string::npos);
}

// Radar detections of `observer` that fall inside `target`'s box grown by `margin_m` (truth poses) with the range
// rate of a reflection off it (within 1 m/s of the true relative velocity along the ray): the ghosts of the radar
// model's double bounces off the car ahead (twice its range and range rate) can land in the box behind it.
int DetectionsOf(const Scenario& s, const SimOutput& out, const std::string& observer, const std::string& target,
                 double margin_m) {
  const SimVehicle* observing = nullptr;
  const SimVehicle* seen = nullptr;
  for (const auto& v : s.vehicles) {
    if (v.vehicle.vehicle_id == observer) observing = &v;
    if (v.vehicle.vehicle_id == target) seen = &v;
  }
  EXPECT_TRUE(observing && seen);
  const auto& poses_o = out.truth.at(observer);
  const auto& poses_t = out.truth.at(target);
  const auto index = [](const std::vector<StampedPose2d>& poses, int64_t stamp_ns) {
    const auto it = std::lower_bound(poses.begin(), poses.end(), stamp_ns,
                                     [](const StampedPose2d& p, int64_t t) { return p.stamp_ns < t; });
    return std::min<std::size_t>(static_cast<std::size_t>(it - poses.begin()), poses.size() - 2);
  };
  const auto at = [&](const std::vector<StampedPose2d>& poses, int64_t stamp_ns) {
    return poses[index(poses, stamp_ns)].T_world_vehicle;
  };
  const auto velocity = [&](const std::vector<StampedPose2d>& poses, int64_t stamp_ns) {
    const std::size_t i = index(poses, stamp_ns);
    return Eigen::Vector2d((poses[i + 1].T_world_vehicle.translation() - poses[i].T_world_vehicle.translation()) /
                           (1e-9 * static_cast<double>(poses[i + 1].stamp_ns - poses[i].stamp_ns)));
  };
  int hits = 0;
  for (const auto& r : out.records) {
    if (r.vehicle_id != observer) continue;
    const auto* scan = std::get_if<RadarScan>(&r.message.payload);
    if (!scan) continue;
    const RadarMount* mount = observing->vehicle.rig.FindRadar(scan->sensor_id);
    EXPECT_NE(mount, nullptr);
    const Rigid2d T_world_sensor = at(poses_o, r.message.stamp_ns) * mount->T_vehicle_sensor_2d();
    const Rigid2d T_target_world = at(poses_t, r.message.stamp_ns).inverse();
    for (const RadarDetection& d : scan->detections) {
      const Eigen::Vector2d p_world = T_world_sensor * d.PointInSensorPlane();
      const Eigen::Vector2d p = T_target_world * p_world;
      const Eigen::Vector2d ray = (p_world - T_world_sensor.translation()).normalized();
      const double range_rate_mps = ray.dot(velocity(poses_t, r.message.stamp_ns) - velocity(poses_o, r.message.stamp_ns));
      if (std::abs(p.x() - seen->center_offset_m) <= 0.5 * seen->length_m + margin_m &&
          std::abs(p.y()) <= 0.5 * seen->width_m + margin_m && d.range_rate_mps &&
          std::abs(*d.range_rate_mps - range_rate_mps) < 1.0) {
        ++hits;
      }
    }
  }
  return hits;
}

// The point of the scenario: the middle car hides the target from every radar of the ego, whose radars see the
// middle car; the middle car's radars see the target.
TEST(CcrbTest, TheMiddleCarHidesTheTargetFromTheEgo) {
  const Scenario s = Make("ccrb", 0);
  const SimOutput out = Simulate(s, 1);
  EXPECT_EQ(DetectionsOf(s, out, "ccrb-ego", "ccrb-target", 0.5), 0);
  EXPECT_GT(DetectionsOf(s, out, "ccrb-ego", "ccrb-middle", 0.5), 100);
  EXPECT_GT(DetectionsOf(s, out, "ccrb-middle", "ccrb-target", 0.5), 100);
}

TEST(CrossingTest, NoGnssAndTheCarsMeet) {
  const Scenario s = Make("crossing", 0);
  const SimOutput out = Simulate(s, 1);
  ASSERT_EQ(out.truth.size(), 2u);
  for (const auto& r : out.records) EXPECT_FALSE(std::holds_alternative<GnssFix>(r.message.payload));
  const Truth truth = MakeTruth(s, out, 1);
  for (const auto& [id, gnss] : truth.gnss) EXPECT_FALSE(gnss) << id;
  double closest = 1e9;
  for (std::size_t i = 0; i < out.truth.at("cross-east").size(); ++i) closest = std::min(closest, Gap(out, "cross-east", "cross-west", i));
  EXPECT_GT(Gap(out, "cross-east", "cross-west", 0), 500.0);
  EXPECT_LT(closest, 6.0);
  EXPECT_GT(Gap(out, "cross-east", "cross-west", out.truth.at("cross-east").size() - 1), 500.0);
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = d.squaredNorm() > 0.0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

double DistanceToLines(const Eigen::Vector2d& p, const std::vector<Polyline>& lines) {
  double best = 1e18;
  for (const auto& l : lines) {
    for (std::size_t i = 0; i + 1 < l.size(); ++i) best = std::min(best, DistanceToSegment(p, l[i], l[i + 1]));
  }
  return best;
}

TEST(TruthBoundaryTest, HighwayBoundariesAreItsGuardrailsAndTheCarsDriveTheEastboundCarriageway) {
  const Scenario s = Make("highway", 0);
  const Truth truth = MakeTruth(s, SimOutput{}, 1);
  std::vector<Polyline> rails;
  for (const auto& w : s.world.walls) {
    if (w.kind == ObjectKind::kGuardrail) rails.push_back({w.a_m, w.b_m});
  }
  ASSERT_FALSE(rails.empty());
  std::size_t checked = 0;
  for (std::size_t k = 0; k < truth.road_boundaries.size(); ++k) {
    const Polyline& line = truth.road_boundaries[k];
    for (std::size_t i = 0; i < line.size(); i += 25, ++checked) {
      EXPECT_LT(DistanceToLines(line[i], rails), 0.02) << "boundary " << k << " point " << i;
      // The carriageway edge it comes from: 1.4 m inside on the median (left) side, 1.0 m on the outer side.
      const double setback = (line[i] - truth.carriageway_edges[k][i]).norm();
      EXPECT_TRUE(std::abs(setback - 1.4) < 1e-6 || std::abs(setback - 1.0) < 1e-6) << setback;
    }
  }
  EXPECT_GT(checked, 500u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(s.roads[i].boundary_setback_left_m, 1.4, 1e-12);
    EXPECT_NEAR(s.roads[i].boundary_setback_right_m, 1.0, 1e-12);
  }
  // Both fleet cars (middle and fast lane, eastbound) are on road 0 only, the whole way.
  for (const auto& v : s.vehicles) {
    for (double t = 0.0; t < s.duration_s; t += 5.0) {
      EXPECT_EQ(RoadsAt(truth.road_centrelines, v.At(t).T_world_vehicle.translation()), (std::vector<std::size_t>{0}))
          << v.vehicle.vehicle_id << " at " << t << " s";
    }
  }
}

TEST(TruthBoundaryTest, RuralBoundariesRunThroughTheDelineatorsAndCurbedRoadsKeepTheirEdges) {
  const Scenario rural = Make("rural-bends", 0);
  const Truth truth = MakeTruth(rural, SimOutput{}, 1);
  std::size_t posts = 0;
  for (const auto& p : rural.world.poles) {
    if (p.kind != ObjectKind::kDelineator) continue;
    ++posts;
    EXPECT_LT(DistanceToLines(p.center_m, truth.road_boundaries), 0.02);
    EXPECT_NEAR(DistanceToLines(p.center_m, truth.carriageway_edges), 0.75, 0.02);
  }
  EXPECT_GT(posts, 20u);
  // Where curbs sit at the edge, the physical boundary is the edge.
  for (const std::string name : {"urban-loop", "crossing", "convoy"}) {
    const Scenario s = Make(name, 0);
    const Truth t = MakeTruth(s, SimOutput{}, 1);
    EXPECT_EQ(t.road_boundaries, t.carriageway_edges) << name;
  }
}

TEST(ScenarioRealismTest, DimensionsAndSpeeds) {
  // Highway traffic at 25-33 m/s, rural bends of 50-300 m radius, parked trucks 2.5 x 10-12 m in the lot.
  const Scenario highway = Make("highway", 0);
  for (const auto& m : highway.movers) EXPECT_TRUE(m.speed_mps >= 25.0 && m.speed_mps <= 33.0) << m.kind;
  for (const auto& v : highway.vehicles) EXPECT_TRUE(v.speed_mps >= 25.0 && v.speed_mps <= 33.0);
  const Scenario rural = Make("rural-bends", 0);
  double min_r = 1e9, max_r = 0.0;
  for (double x = 0.0; x < rural.roads[0].centreline.length_m(); x += 1.0) {
    const Path& c = rural.roads[0].centreline;
    const double k = std::abs(c.At(x).curvature_1pm);
    // Bends only, not their clothoid transitions (where the curvature changes along the road).
    if (k > 1e-9 && std::abs(c.At(x - 0.5).curvature_1pm - c.At(x + 0.5).curvature_1pm) < 1e-9) {
      min_r = std::min(min_r, 1.0 / k);
      max_r = std::max(max_r, 1.0 / k);
    }
  }
  EXPECT_NEAR(min_r, 50.0, 1e-6);
  EXPECT_NEAR(max_r, 300.0, 1e-6);
  EXPECT_TRUE(rural.world.walls.size() < 100u) << "sparse roadside evidence";
  const Scenario lot = Make("parking-lot", 0);
  int truck_sides = 0;  // two long sides per parked truck, bus or trailer
  for (const auto& w : lot.world.walls) {
    const double len = (w.b_m - w.a_m).norm();
    if (w.kind == ObjectKind::kParkedVehicle && len >= 10.0 && len <= 12.0) ++truck_sides;
  }
  EXPECT_GT(truck_sides / 2, 60);
  // The truck comes back to area 1 after area 2: it passes (60, -1.75) three times.
  const SimVehicle& truck = lot.vehicles[0];
  int passes = 0;
  bool near = false;
  for (double t = 0.0; t < lot.duration_s; t += 0.1) {
    const bool now = (truck.At(t).T_world_vehicle.translation() - Eigen::Vector2d(60.0, -1.75)).norm() < 3.0;
    if (now && !near) ++passes;
    near = now;
  }
  EXPECT_GE(passes, 3);
}

}  // namespace
}  // namespace fleetslam::sim
