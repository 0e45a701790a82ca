#include "client/log_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <vector>

namespace fleetslam {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("fleetslam_log_test_" + name)).string();
}

TEST(LogFileTest, WritesAndReadsBack) {
  const std::string path = TempPath("roundtrip.log");
  v1::LogHeader header;
  header.set_description("test");
  header.add_vehicles()->set_vehicle_id("car-1");
  auto writer = LogWriter::Create(path, header);
  ASSERT_TRUE(writer.ok());
  for (uint64_t i = 1; i <= 100; ++i) {
    v1::LogRecord r;
    r.set_vehicle_id("car-1");
    r.mutable_message()->set_seq(i);
    if (i % 2) {
      r.mutable_message()->mutable_wheel_speed()->set_speed_mps(static_cast<double>(i));
    } else {
      r.mutable_message()->mutable_radar_scan()->add_detections()->set_range_m(static_cast<double>(i));
    }
    ASSERT_TRUE((*writer)->Append(r).ok());
  }
  ASSERT_TRUE((*writer)->Close().ok());
  auto reader = LogReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status().ToString();
  EXPECT_EQ((*reader)->header().format_version(), kLogFormatVersion);
  EXPECT_EQ((*reader)->header().vehicles(0).vehicle_id(), "car-1");
  v1::LogRecord r;
  uint64_t n = 0;
  while ((*reader)->Next(&r)) {
    EXPECT_EQ(r.message().seq(), ++n);
    // Records are independent: a scan read after another scan has only its own detections.
    if (n % 2 == 0) {
      EXPECT_EQ(r.message().radar_scan().detections_size(), 1);
    }
  }
  EXPECT_EQ(n, 100u);
  EXPECT_TRUE((*reader)->status().ok());
}

TEST(LogFileTest, ReadsALogFromAStream) {
  const std::string path = TempPath("stream.log");
  v1::LogHeader header;
  header.set_description("in memory");
  auto writer = LogWriter::Create(path, header);
  ASSERT_TRUE(writer.ok());
  for (uint64_t i = 1; i <= 3; ++i) {
    v1::LogRecord r;
    r.mutable_message()->set_seq(i);
    ASSERT_TRUE((*writer)->Append(r).ok());
  }
  ASSERT_TRUE((*writer)->Close().ok());
  std::ifstream file(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  auto reader = LogReader::FromStream(std::make_unique<std::istringstream>(bytes), "memory.log");
  ASSERT_TRUE(reader.ok()) << reader.status().ToString();
  EXPECT_EQ((*reader)->header().description(), "in memory");
  v1::LogRecord r;
  uint64_t n = 0;
  while ((*reader)->Next(&r)) EXPECT_EQ(r.message().seq(), ++n);
  EXPECT_EQ(n, 3u);
  EXPECT_TRUE((*reader)->status().ok());
  // Errors name the stream by the name given.
  auto cut = LogReader::FromStream(std::make_unique<std::istringstream>(bytes.substr(0, bytes.size() - 1)), "memory.log");
  ASSERT_TRUE(cut.ok());
  while ((*cut)->Next(&r)) {
  }
  EXPECT_EQ((*cut)->status().message(), "memory.log: record 2 is truncated or corrupt");
  EXPECT_EQ(LogReader::FromStream(std::make_unique<std::istringstream>("FLSLMLO"), "short.log").status().message(),
            "short.log is not a fleetslam log (bad magic; expected \"FLSLMLOG\")");
}

TEST(LogFileTest, ScanLogCountsRecordsAndTheirStampSpan) {
  const std::string path = TempPath("extent.log");
  auto writer = LogWriter::Create(path, v1::LogHeader());
  ASSERT_TRUE(writer.ok());
  // Two vehicles interleaved: the stamps are not in order over the file.
  const std::vector<int64_t> stamps_ns = {2'000'000'000, 1'500'000'000, 3'000'000'000, 2'500'000'000};
  for (int64_t stamp_ns : stamps_ns) {
    v1::LogRecord r;
    r.mutable_message()->set_stamp_ns(stamp_ns);
    ASSERT_TRUE((*writer)->Append(r).ok());
  }
  ASSERT_TRUE((*writer)->Close().ok());
  const auto extent = ScanLog(path);
  ASSERT_TRUE(extent.ok()) << extent.status().ToString();
  EXPECT_EQ(extent->records, 4u);
  EXPECT_EQ(extent->first_stamp_ns, 1'500'000'000);
  EXPECT_EQ(extent->last_stamp_ns, 3'000'000'000);
  EXPECT_DOUBLE_EQ(extent->span_s(), 1.5);
  EXPECT_EQ(ScanLog(TempPath("missing.log")).status().code(), StatusCode::kNotFound);
}

TEST(LogFileTest, RejectsForeignFilesAndReportsTruncation) {
  const std::string foreign = TempPath("foreign.log");
  std::ofstream(foreign) << "hello world, not a log";
  EXPECT_NE(LogReader::Open(foreign).status().message().find("bad magic"), std::string::npos);

  const std::string path = TempPath("truncated.log");
  auto writer = LogWriter::Create(path, v1::LogHeader());
  v1::LogRecord r;
  r.mutable_message()->mutable_radar_scan()->set_sensor_id(std::string(200, 'x'));
  ASSERT_TRUE((*writer)->Append(r).ok());
  ASSERT_TRUE((*writer)->Close().ok());
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 50);
  auto reader = LogReader::Open(path);
  ASSERT_TRUE(reader.ok());
  EXPECT_FALSE((*reader)->Next(&r));
  EXPECT_NE((*reader)->status().message().find("record 0 is truncated"), std::string::npos);
  EXPECT_EQ(LogReader::Open(TempPath("missing.log")).status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace fleetslam
