#include "core/dataset/carmen_reader.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>

#include "core/common/math.h"

namespace fleetslam {
namespace {

// Four beams (even: 45 deg apart from -90 deg), one "no return" at 50 m.
constexpr const char* kLog =
    "# message formats defined: PARAM SYNC ODOM FLASER\n"
    "PARAM robot_frontlaser_offset 0.1 nohost 0\n"
    "ODOM 0 0 0 0 0 0 0.2 pippo 0.2\n"
    "FLASER 4 1.0 2.5 50 3.25 0.5 -0.25 0.1 0.5 -0.25 0.1 1.5 pippo 1.5\n"
    "\n"
    "FLASER 4 1.0 2.0 3.0 4.0 1.5 -0.25 7.0 1.5 -0.25 7.0 2.5 pippo 2.5\n";

TEST(CarmenReaderTest, ParsesScansParamsAndGeometry) {
  StatusOr<CarmenLog> log = ParseCarmenLog(kLog, "dir/intel-corrected.log.gz");
  ASSERT_TRUE(log.ok()) << log.status().message();
  EXPECT_EQ(log->name, "intel");
  ASSERT_EQ(log->scans.size(), 2u);
  EXPECT_EQ(log->skipped_lines, 1);
  const CarmenScan& s = log->scans[0];
  EXPECT_EQ(s.line, 4);
  EXPECT_DOUBLE_EQ(s.stamp_s, 1.5);
  ASSERT_EQ(s.ranges_m.size(), 4u);
  EXPECT_DOUBLE_EQ(s.ranges_m[3], 3.25);
  EXPECT_DOUBLE_EQ(s.x_m, 0.5);
  EXPECT_DOUBLE_EQ(s.y_m, -0.25);
  EXPECT_DOUBLE_EQ(s.angle_min_rad, -0.5 * kPi);
  EXPECT_DOUBLE_EQ(s.angle_increment_rad, 0.25 * kPi);
  EXPECT_NEAR(log->scans[1].theta_rad, NormalizeAngle(7.0), 1e-12);  // normalised
  EXPECT_DOUBLE_EQ(CarmenMaxRangeM(*log), 50.0);                     // no PARAM: the default
  EXPECT_DOUBLE_EQ(CarmenFrontLaserOffsetM(*log), 0.1);
}

TEST(CarmenReaderTest, OddBeamCountsSpanBothEdges) {
  StatusOr<CarmenLog> log = ParseCarmenLog(
      "PARAM robot_front_laser_max 50 1.0 b21 1.0\nFLASER 3 1 2 3 0 0 0 0 0 0 1.0 h 1.0\n", "csail.log");
  ASSERT_TRUE(log.ok()) << log.status().message();
  EXPECT_DOUBLE_EQ(log->scans[0].angle_increment_rad, 0.5 * kPi);  // -90, 0, +90 deg
  EXPECT_DOUBLE_EQ(CarmenMaxRangeM(*log), 50.0);
}

TEST(CarmenReaderTest, MalformedLinesNameFileAndLine) {
  struct Case {
    const char* text;
    const char* expected;
  } cases[] = {
      {"FLASER 4 1 2 3 0 0 0 0 0 1.0\n", "x.log:1: FLASER: 4 beams need at least 13 fields, got 11"},
      {"PARAM a b\nFLASER 2 1 nan 0 0 0 0 0 0 1.0\n", "x.log:2: FLASER: range 2 \"nan\" is not a non-negative number"},
      {"FLASER 2 1 -1 0 0 0 0 0 0 1.0\n", "range 2 \"-1\""},
      {"FLASER 2.5 1 1 0 0 0 0 0 0 1.0\n", "beam count"},
      {"FLASER 999999999 1\n", "beam count"},
      {"FLASER\n", "beam count"},
      {"FLASER 2 1 1 0 zero 0 0 0 0 1.0\n", "y \"zero\""},
      {"FLASER 2 1 1 0 0 0 0 0 0 1.0x\n", "ipc_time \"1.0x\""},
      {"PARAM robot_front_laser_max\n", "x.log:1: PARAM"},
      {"PARAM robot_front_laser_max big\nFLASER 2 1 1 0 0 0 0 0 0 1.0\n", "robot_front_laser_max"},
      {"ODOM 0 0 0 0 0 0 1 h 1\n", "no FLASER lines"},
  };
  for (const Case& c : cases) {
    StatusOr<CarmenLog> log = ParseCarmenLog(c.text, "x.log");
    ASSERT_FALSE(log.ok()) << c.text;
    EXPECT_NE(log.status().message().find(c.expected), std::string::npos) << c.text << " -> " << log.status().message();
  }
}

TEST(CarmenReaderTest, ReadsGzipAndReportsMissingOrTruncatedFiles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "carmen_reader_test";
  std::filesystem::create_directories(dir);
  const std::string gz = (dir / "tiny-corrected.log.gz").string();
  gzFile f = gzopen(gz.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  const std::string text(kLog);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  gzclose(f);
  StatusOr<CarmenLog> log = ReadCarmenLog(gz);
  ASSERT_TRUE(log.ok()) << log.status().message();
  EXPECT_EQ(log->name, "tiny");
  EXPECT_EQ(log->scans.size(), 2u);

  EXPECT_FALSE(ReadCarmenLog((dir / "missing.log.gz").string()).ok());
  const auto size = std::filesystem::file_size(gz);
  std::filesystem::resize_file(gz, size - 6);  // the gzip trailer is 8 bytes
  EXPECT_FALSE(ReadCarmenLog(gz).ok());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fleetslam
