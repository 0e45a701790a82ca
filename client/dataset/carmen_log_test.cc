#include "client/dataset/carmen_log.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <variant>

#include "api/translate.h"
#include "client/dataset/carmen_test_util.h"
#include "client/log_file.h"
#include "core/common/math.h"

namespace fleetslam {
namespace {

// Three scans of six beams (-90..+60 deg, 30 deg apart), one "no return" (50 m) and one zero reading.
CarmenLog TinyLog() {
  StatusOr<CarmenLog> log = ParseCarmenLog(
      "PARAM robot_frontlaser_offset 0.2 nohost 0\n"
      "FLASER 6 1 2 50 3 0 4 0 0 0 0 0 0 5.0 h 5.0\n"
      "FLASER 6 1 2 3 4 5 6 1.0 0.0 0.1 1.0 0.0 0.1 8.0 h 8.0\n"
      "FLASER 6 1 2 3 4 5 6 2.0 0.5 0.4 2.0 0.5 0.4 11.0 h 11.0\n",
      "tiny-corrected.log.gz");
  EXPECT_TRUE(log.ok()) << log.status().message();
  return *log;
}

TEST(CarmenLogTest, ConvertsAndRoundTripsThroughALogFile) {
  CarmenOdometryOptions options;
  options.seed = 3;
  StatusOr<CarmenConversion> c = CarmenToLog(TinyLog(), options);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->invalid_records, 0) << (c->invalid_record_messages.empty() ? "" : c->invalid_record_messages[0]);
  EXPECT_EQ(c->scans, 3u);
  EXPECT_EQ(c->detections, 16u);
  EXPECT_EQ(c->dropped_no_return, 2u);
  ASSERT_EQ(c->vehicles[0].reference.size(), 3u);
  EXPECT_EQ(c->vehicles[0].reference[1].stamp_ns, 8'000'000'000);

  const std::filesystem::path path = std::filesystem::temp_directory_path() / "carmen_log_test.log";
  {
    StatusOr<std::unique_ptr<LogWriter>> writer = LogWriter::Create(path.string(), c->header);
    ASSERT_TRUE(writer.ok());
    for (const v1::LogRecord& r : c->records) ASSERT_TRUE((*writer)->Append(r).ok());
    ASSERT_TRUE((*writer)->Close().ok());
  }
  StatusOr<std::unique_ptr<LogReader>> reader = LogReader::Open(path.string());
  ASSERT_TRUE(reader.ok());
  const v1::LogHeader& header = (*reader)->header();
  ASSERT_EQ(header.vehicles_size(), 1);
  EXPECT_EQ(header.vehicles(0).vehicle_id(), "carmen-tiny");
  EXPECT_FALSE(header.has_geodetic_origin());
  StatusOr<VehicleDescription> vehicle = FromProto(header.vehicles(0));
  ASSERT_TRUE(vehicle.ok());
  ASSERT_EQ(vehicle->rig.radars.size(), 1u);
  const RadarMount& mount = vehicle->rig.radars[0];
  EXPECT_EQ(mount.model, RadarModel::kGenericRange);
  EXPECT_DOUBLE_EQ(mount.max_range_m, 50.0);
  EXPECT_DOUBLE_EQ(mount.T_vehicle_sensor.translation().x(), 0.2);
  EXPECT_EQ(header.ground_truth().dataset(), "carmen");
  EXPECT_EQ(header.ground_truth().ego_poses_size(), 3);
  EXPECT_EQ(header.ground_truth().measurement_poses_size(), 3);

  uint64_t last_seq = 0;
  int64_t last_stamp = 0;
  size_t scans = 0, wheel = 0, imu = 0;
  std::vector<RadarScan> read_scans;
  for (v1::LogRecord r; (*reader)->Next(&r);) {
    StatusOr<SensorMessage> m = FromProto(r.message());
    ASSERT_TRUE(m.ok()) << m.status().message();
    EXPECT_EQ(m->seq, last_seq + 1);
    EXPECT_GE(m->stamp_ns, last_stamp);
    last_seq = m->seq;
    last_stamp = m->stamp_ns;
    if (const auto* s = std::get_if<RadarScan>(&m->payload)) {
      ++scans;
      read_scans.push_back(*s);
    }
    wheel += std::holds_alternative<WheelSpeed>(m->payload) ? 1 : 0;
    imu += std::holds_alternative<Imu>(m->payload) ? 1 : 0;
  }
  ASSERT_TRUE((*reader)->status().ok());
  EXPECT_EQ(scans, 3u);
  EXPECT_EQ(wheel, c->vehicles[0].odometry.samples.size());
  EXPECT_EQ(imu, wheel);
  ASSERT_EQ(read_scans[0].detections.size(), 4u);  // 50 m and 0 m dropped
  EXPECT_DOUBLE_EQ(read_scans[0].detections[2].range_m, 3.0);
  EXPECT_NEAR(read_scans[0].detections[2].azimuth_rad, 0.0, 1e-12);  // beam 3: -90 + 3 * 30 deg
  EXPECT_FALSE(read_scans[0].detections[0].range_rate_mps.has_value());
  std::filesystem::remove(path);
}

// 181 beams: the last one is at +90 deg, on the edge of the 180 deg mount, and a server takes it.
TEST(CarmenLogTest, A181BeamLogConvertsWithEveryRecordValid) {
  std::string text;
  for (int k = 0; k < 3; ++k) {
    text += "FLASER 181";
    for (int i = 0; i < 181; ++i) text += i == 90 ? " 81.9" : " 3.5";
    text += " " + std::to_string(0.5 * k) + " 0 0 0 0 0 " + std::to_string(10.0 + 3.0 * k) + " h 0\n";
  }
  StatusOr<CarmenLog> log = ParseCarmenLog("PARAM robot_front_laser_max 81.9 h 0\n" + text, "b-corrected.log");
  ASSERT_TRUE(log.ok()) << log.status().message();
  StatusOr<CarmenConversion> c = CarmenToLog(*log, {});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->invalid_records, 0) << (c->invalid_record_messages.empty() ? "" : c->invalid_record_messages[0]);
  EXPECT_EQ(c->detections, 3u * 180u);
  EXPECT_EQ(c->dropped_no_return, 3u);
  EXPECT_DOUBLE_EQ(c->header.vehicles(0).rig().radars(0).azimuth_fov_rad(), kPi);
  const auto& last = c->records.back().message().radar_scan().detections();
  ASSERT_EQ(last.size(), 180);
  EXPECT_NEAR(last[last.size() - 1].azimuth_rad(), 0.5 * kPi, 1e-12);
}

// Neither ipc_time nor logger_time: the stamps are rebuilt from the motion, and the log converts.
TEST(CarmenLogTest, ALogWithoutStampsConvertsWithRebuiltStamps) {
  StatusOr<CarmenLog> log = ParseCarmenLog(
      "FLASER 4 1 2 3 4 0 0 0 0 0 0 0 h 0\n"
      "FLASER 4 1 2 3 4 1 0 0 1 0 0 0 h 0\n"
      "FLASER 4 1 2 3 4 2 0 0.2 2 0 0.2 0 h 0\n",
      "z.log");
  ASSERT_TRUE(log.ok()) << log.status().message();
  EXPECT_EQ(log->unstamped_scans, 3);
  StatusOr<CarmenConversion> c = CarmenToLog(*log, {});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_TRUE(c->timing.rebuilt);
  EXPECT_EQ(c->timing.unstamped, 3);
  EXPECT_EQ(c->invalid_records, 0) << (c->invalid_record_messages.empty() ? "" : c->invalid_record_messages[0]);
  EXPECT_EQ(c->vehicles[0].reference.front().stamp_ns, 1'000'000'000);
  EXPECT_GT(c->vehicles[0].reference[1].stamp_ns, c->vehicles[0].reference[0].stamp_ns);
}

// ROBOTLASER1 only: the message's geometry (270 deg, 5 beams), maximum range (each scan's own) and laser offset.
TEST(CarmenLogTest, ConvertsRobotLaser1WithItsOwnGeometry) {
  auto line = [](double x, double stamp, double max_range, const char* ranges) {
    char buffer[512];
    std::snprintf(buffer, sizeof(buffer),
                  "ROBOTLASER1 0 %.12f %.12f %.12f %g 0.01 0 5 %s 0 %.6f 0.1 0 %.6f 0.1 0 0 0 0 0 0 %g h %g\n",
                  -0.75 * kPi, 1.5 * kPi, 0.375 * kPi, max_range, ranges, x + 0.2, x, stamp, stamp);
    return std::string(buffer);
  };
  StatusOr<CarmenLog> log = ParseCarmenLog(
      line(0.0, 5.0, 30.0, "1 2 30 4 5") + line(1.0, 8.0, 20.0, "1 2 25 4 5") + line(2.0, 11.0, 30.0, "1 2 3 4 5"),
      "fr-079.log");
  ASSERT_TRUE(log.ok()) << log.status().message();
  StatusOr<CarmenConversion> c = CarmenToLog(*log, {});
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->invalid_records, 0) << (c->invalid_record_messages.empty() ? "" : c->invalid_record_messages[0]);
  EXPECT_EQ(c->dropped_no_return, 2u);  // 30 of 30 m and 25 of 20 m
  EXPECT_EQ(c->detections, 13u);
  const v1::RadarMount& mount = c->header.vehicles(0).rig().radars(0);
  EXPECT_NEAR(mount.azimuth_fov_rad(), 1.5 * kPi, 1e-9);
  EXPECT_DOUBLE_EQ(mount.max_range_m(), 30.0);
  EXPECT_NEAR(mount.t_vehicle_sensor().translation_m().x(), 0.2, 1e-6);
  ASSERT_EQ(c->vehicles[0].reference.size(), 3u);
  EXPECT_NEAR(c->vehicles[0].reference[1].x_m, 1.0, 1e-9);  // robot_pose
  EXPECT_NEAR(c->vehicles[0].reference[1].y_m, 0.1, 1e-9);
  EXPECT_EQ(c->vehicles[0].reference[1].stamp_ns, 8'000'000'000);
  const auto& last = c->records.back().message().radar_scan().detections();
  ASSERT_EQ(last.size(), 5);
  EXPECT_NEAR(last[0].azimuth_rad(), -0.75 * kPi, 1e-9);
  EXPECT_NEAR(last[4].azimuth_rad(), 0.75 * kPi, 1e-9);
}

TEST(CarmenLogTest, ReferenceAsTum) {
  const std::string tum = FormatCarmenTum({{1'500'000'000, 1.0, -2.0, 3.14159265358979}});
  EXPECT_EQ(tum, "1.500000000 1.000000 -2.000000 0 0 0 1.000000000 0.000000000\n");
}

TEST(CarmenLogTest, RejectsLogsWithOneScan) {
  CarmenLog log = TinyLog();
  log.scans.resize(1);
  EXPECT_FALSE(CarmenToLog(log, {}).ok());
}

// The fleet split: K stretches of N / K scans, each reaching o = round(F N / K / 2) into its neighbours.
TEST(CarmenLogTest, StretchesOverlapAndAreClippedToTheLog) {
  auto ranges = [](size_t n, int k, double f) {
    std::vector<std::pair<size_t, size_t>> out;
    for (const CarmenStretch& s : CarmenStretches(n, k, f)) out.emplace_back(s.begin, s.end);
    return out;
  };
  using R = std::vector<std::pair<size_t, size_t>>;
  EXPECT_EQ(ranges(20, 1, 0.2), (R{{0, 20}}));
  EXPECT_EQ(ranges(20, 2, 0.2), (R{{0, 11}, {9, 20}}));                     // o = round(1.0) = 1
  EXPECT_EQ(ranges(10, 3, 0.5), (R{{0, 4}, {2, 7}, {5, 10}}));              // 0, 3, 6, 10; o = round(0.83) = 1
  EXPECT_EQ(ranges(10, 3, 0.0), (R{{0, 3}, {3, 6}, {6, 10}}));              // no overlap: a tiling
  EXPECT_EQ(ranges(100, 4, 1.0), (R{{0, 38}, {12, 63}, {37, 88}, {62, 100}}));  // o = round(12.5) = 13
}

TEST(CarmenLogTest, EachVehicleGetsItsOwnOdometrySeed) {
  EXPECT_EQ(CarmenVehicleOdometrySeed(0, 0), 0u);
  EXPECT_EQ(CarmenVehicleOdometrySeed(0, 3), 0u);
  std::set<uint32_t> seeds;
  for (uint32_t s = 1; s <= 3; ++s) {
    for (int k = 0; k < 4; ++k) {
      const uint32_t seed = CarmenVehicleOdometrySeed(s, k);
      EXPECT_NE(seed, 0u);
      EXPECT_EQ(seed, CarmenVehicleOdometrySeed(s, k));  // a function of (S, k) only
      seeds.insert(seed);
    }
  }
  EXPECT_EQ(seeds.size(), 12u);
}

Rigid2d Planar(const v1::Pose3D& pose) {
  const StatusOr<Eigen::Isometry3d> T = PoseFromProto("pose", pose);
  EXPECT_TRUE(T.ok());
  return T.ok() ? ProjectToPlane(*T) : Rigid2d();
}

StatusOr<CarmenConversion> Fleet(const CarmenLog& log, uint32_t seed, int vehicles, bool unknown_frames = false) {
  CarmenOdometryOptions odometry;
  odometry.seed = seed;
  CarmenFleetOptions fleet;
  fleet.vehicles = vehicles;
  fleet.unknown_frames = unknown_frames;
  fleet.frames_seed = 5;
  return CarmenToLog(log, odometry, fleet);
}

TEST(CarmenLogTest, SplitsIntoRetimedVehiclesMergedInTimeOrder) {
  const CarmenLog log = SyntheticCarmenLog(21);
  StatusOr<CarmenConversion> single = CarmenToLog(log, {});
  ASSERT_TRUE(single.ok()) << single.status().message();
  const std::vector<int64_t>& stamps = single->timing.scan_stamps_ns;
  StatusOr<CarmenConversion> c = Fleet(log, 3, 3);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->invalid_records, 0) << (c->invalid_record_messages.empty() ? "" : c->invalid_record_messages[0]);
  EXPECT_EQ(c->timing.scan_stamps_ns, stamps);

  // 21 / 3 = 7 scans per stretch, o = round(0.2 * 7 / 2) = 1.
  ASSERT_EQ(c->vehicles.size(), 3u);
  const std::vector<std::pair<size_t, size_t>> expected = {{0, 8}, {6, 15}, {13, 21}};
  ASSERT_EQ(c->header.vehicles_size(), 3);
  EXPECT_FALSE(c->header.has_ground_truth());
  ASSERT_EQ(c->header.vehicle_ground_truth_size(), 3);
  for (size_t k = 0; k < 3; ++k) {
    const CarmenVehicleConversion& v = c->vehicles[k];
    EXPECT_EQ(v.vehicle_id, "carmen-fleet-" + std::to_string(k));
    EXPECT_EQ(c->header.vehicles(static_cast<int>(k)).vehicle_id(), v.vehicle_id);
    EXPECT_EQ(c->header.vehicles(static_cast<int>(k)).rig().SerializeAsString(),
              single->header.vehicles(0).rig().SerializeAsString());  // the same laser mount
    EXPECT_EQ(v.stretch.begin, expected[k].first);
    EXPECT_EQ(v.stretch.end, expected[k].second);
    EXPECT_EQ(v.scans, v.stretch.end - v.stretch.begin);
    // Re-timed: every stamp moved by one offset, so that the stretch starts at the log's first scan.
    EXPECT_EQ(v.time_shift_ns, stamps.front() - stamps[v.stretch.begin]);
    ASSERT_EQ(v.reference.size(), v.scans);
    for (size_t i = 0; i < v.scans; ++i) {
      EXPECT_EQ(v.reference[i].stamp_ns, stamps[v.stretch.begin + i] + v.time_shift_ns);
      EXPECT_EQ(v.reference[i].x_m, single->vehicles[0].reference[v.stretch.begin + i].x_m);
    }
    EXPECT_EQ(v.reference.front().stamp_ns, stamps.front());
    EXPECT_EQ(v.odometry.samples.front().stamp_ns, stamps.front());
    EXPECT_EQ(v.odometry.samples.back().stamp_ns, v.reference.back().stamp_ns);
    EXPECT_TRUE(v.T_carmen_frame.translation().isZero() && v.T_carmen_frame.yaw_rad() == 0.0);
    // Without unknown frames the header truth is in the common (CARMEN) frame.
    const v1::EvaluationTruth& truth = c->header.vehicle_ground_truth(static_cast<int>(k));
    EXPECT_EQ(truth.vehicle_id(), v.vehicle_id);
    ASSERT_EQ(truth.ego_poses_size(), static_cast<int>(v.scans));
    EXPECT_EQ(truth.ego_poses(2).stamp_ns(), v.reference[2].stamp_ns);
    EXPECT_NEAR(truth.ego_poses(2).t_world_vehicle().translation_m().x(), v.reference[2].x_m, 1e-12);
  }
  EXPECT_EQ(c->scans, 8u + 9u + 8u);  // the overlaps count for both vehicles

  // One time-ordered log; per vehicle seq 1, 2, ...; the scans' measurement poses name their own seq.
  std::map<std::string, uint64_t> last_seq;
  std::map<std::string, size_t> scans;
  std::map<std::string, std::vector<uint64_t>> scan_seqs;
  int64_t last_stamp = 0;
  for (const v1::LogRecord& r : c->records) {
    EXPECT_GE(r.message().stamp_ns(), last_stamp);
    last_stamp = r.message().stamp_ns();
    EXPECT_EQ(r.message().seq(), last_seq[r.vehicle_id()] + 1) << r.vehicle_id();
    last_seq[r.vehicle_id()] = r.message().seq();
    if (r.message().has_radar_scan()) {
      ++scans[r.vehicle_id()];
      scan_seqs[r.vehicle_id()].push_back(r.message().seq());
    }
  }
  ASSERT_EQ(last_seq.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const CarmenVehicleConversion& v = c->vehicles[k];
    EXPECT_EQ(scans[v.vehicle_id], v.scans);
    EXPECT_EQ(last_seq[v.vehicle_id], v.scans + 2 * v.odometry.samples.size());
    const v1::EvaluationTruth& truth = c->header.vehicle_ground_truth(static_cast<int>(k));
    for (int i = 0; i < truth.measurement_poses_size(); ++i) {
      EXPECT_EQ(truth.measurement_poses(i).seq(), scan_seqs[v.vehicle_id][static_cast<size_t>(i)]);
    }
  }
  // The vehicles' records interleave: the second vehicle's first record is not after the first one's last.
  size_t first_of_1 = c->records.size(), last_of_0 = 0;
  for (size_t i = 0; i < c->records.size(); ++i) {
    if (c->records[i].vehicle_id() == "carmen-fleet-0") last_of_0 = i;
    if (c->records[i].vehicle_id() == "carmen-fleet-1") first_of_1 = std::min(first_of_1, i);
  }
  EXPECT_LT(first_of_1, last_of_0);
}

TEST(CarmenLogTest, VehiclesOfAFleetDrawTheirOwnOdometryErrors) {
  const CarmenLog log = SyntheticCarmenLog(21);
  StatusOr<CarmenConversion> noisy = Fleet(log, 3, 2);
  ASSERT_TRUE(noisy.ok()) << noisy.status().message();
  const CarmenVehicleConversion &a = noisy->vehicles[0], &b = noisy->vehicles[1];
  EXPECT_EQ(a.odometry_seed, CarmenVehicleOdometrySeed(3, 0));
  EXPECT_EQ(b.odometry_seed, CarmenVehicleOdometrySeed(3, 1));
  EXPECT_NE(a.odometry.scale_error, 0.0);
  EXPECT_NE(b.odometry.scale_error, 0.0);
  EXPECT_NE(a.odometry.scale_error, b.odometry.scale_error);
  EXPECT_NE(a.odometry.gyro_bias_radps, b.odometry.gyro_bias_radps);
  // Seed 0 is noise-free for every vehicle.
  StatusOr<CarmenConversion> clean = Fleet(log, 0, 2);
  ASSERT_TRUE(clean.ok()) << clean.status().message();
  for (const CarmenVehicleConversion& v : clean->vehicles) {
    EXPECT_EQ(v.odometry_seed, 0u);
    EXPECT_EQ(v.odometry.scale_error, 0.0);
    EXPECT_EQ(v.odometry.gyro_bias_radps, 0.0);
  }
}

// Unknown frames change only the header truth: each vehicle's is in its own frame, T_carmen_frame^-1 * reference.
TEST(CarmenLogTest, UnknownFramesMoveEachVehiclesHeaderTruthIntoItsOwnFrame) {
  const CarmenLog log = SyntheticCarmenLog(21);
  StatusOr<CarmenConversion> common = Fleet(log, 3, 2);
  StatusOr<CarmenConversion> own = Fleet(log, 3, 2, true);
  ASSERT_TRUE(common.ok() && own.ok());
  ASSERT_EQ(own->records.size(), common->records.size());
  for (size_t i = 0; i < own->records.size(); ++i) {
    ASSERT_EQ(own->records[i].SerializeAsString(), common->records[i].SerializeAsString()) << i;
  }
  EXPECT_NE(own->vehicles[0].T_carmen_frame.translation(), own->vehicles[1].T_carmen_frame.translation());
  for (size_t k = 0; k < 2; ++k) {
    const CarmenVehicleConversion& v = own->vehicles[k];
    EXPECT_LE(v.T_carmen_frame.translation().cwiseAbs().maxCoeff(), 50.0);
    EXPECT_GT(v.T_carmen_frame.translation().norm(), 0.0);
    const v1::EvaluationTruth& truth = own->header.vehicle_ground_truth(static_cast<int>(k));
    ASSERT_EQ(truth.ego_poses_size(), static_cast<int>(v.reference.size()));
    for (size_t i = 0; i < v.reference.size(); ++i) {
      const CarmenReferencePose& p = v.reference[i];
      EXPECT_EQ(p.x_m, common->vehicles[k].reference[i].x_m);  // the reference itself stays in the CARMEN frame
      const Rigid2d expected = v.T_carmen_frame.inverse() * Rigid2d({p.x_m, p.y_m}, p.theta_rad);
      const Rigid2d in_log = Planar(truth.ego_poses(static_cast<int>(i)).t_world_vehicle());
      EXPECT_NEAR(in_log.x_m(), expected.x_m(), 1e-9);
      EXPECT_NEAR(in_log.y_m(), expected.y_m(), 1e-9);
      EXPECT_NEAR(NormalizeAngle(in_log.yaw_rad() - expected.yaw_rad()), 0.0, 1e-9);
      const Rigid2d measured = Planar(truth.measurement_poses(static_cast<int>(i)).pose().t_world_vehicle());
      EXPECT_NEAR(measured.x_m(), expected.x_m(), 1e-9);
    }
  }
  // The same seed draws the same frames.
  StatusOr<CarmenConversion> again = Fleet(log, 3, 2, true);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->header.SerializeAsString(), own->header.SerializeAsString());
}

// One vehicle (the default) is the conversion as it was: no suffix, no shift, LogHeader.ground_truth, and the
// overlap (meaningless for one stretch) changes nothing.
TEST(CarmenLogTest, OneVehicleIsTheUnsplitLog) {
  const CarmenLog log = SyntheticCarmenLog(21);
  CarmenOdometryOptions odometry;
  odometry.seed = 3;
  StatusOr<CarmenConversion> plain = CarmenToLog(log, odometry);
  CarmenFleetOptions fleet;
  fleet.overlap = 0.7;
  StatusOr<CarmenConversion> one = CarmenToLog(log, odometry, fleet);
  ASSERT_TRUE(plain.ok() && one.ok());
  EXPECT_EQ(one->header.SerializeAsString(), plain->header.SerializeAsString());
  ASSERT_EQ(one->records.size(), plain->records.size());
  for (size_t i = 0; i < one->records.size(); ++i) {
    ASSERT_EQ(one->records[i].SerializeAsString(), plain->records[i].SerializeAsString()) << i;
  }
  ASSERT_EQ(plain->vehicles.size(), 1u);
  const CarmenVehicleConversion& v = plain->vehicles[0];
  EXPECT_EQ(v.vehicle_id, "carmen-fleet");
  EXPECT_EQ(v.time_shift_ns, 0);
  EXPECT_EQ(v.odometry_seed, 3u);  // the seed as given, not a derived one
  EXPECT_EQ(v.stretch.begin, 0u);
  EXPECT_EQ(v.stretch.end, 21u);
  EXPECT_TRUE(plain->header.has_ground_truth());
  EXPECT_EQ(plain->header.ground_truth().vehicle_id(), "carmen-fleet");
  EXPECT_EQ(plain->header.vehicle_ground_truth_size(), 0);
  EXPECT_EQ(plain->header.description().find("split"), std::string::npos);
  // Records in the order the single-vehicle converter writes them: per scan its odometry, then the scan.
  uint64_t seq = 0;
  for (const v1::LogRecord& r : plain->records) EXPECT_EQ(r.message().seq(), ++seq);
  EXPECT_EQ(plain->records.back().message().has_radar_scan(), true);
}

TEST(CarmenLogTest, RejectsStretchesOfFewerThanTwoScans) {
  const CarmenLog log = SyntheticCarmenLog(5);
  EXPECT_TRUE(Fleet(log, 0, 2).ok());
  const StatusOr<CarmenConversion> c = Fleet(log, 0, 3);  // 5 / 3: a stretch of 1 scan (plus o = 0)
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("fewer than two scans"), std::string::npos) << c.status().message();
}

}  // namespace
}  // namespace fleetslam
