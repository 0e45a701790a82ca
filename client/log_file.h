// Reading and writing fleetslam logs (format: proto/fleetslam/v1/log.proto): the 8-byte magic "FLSLMLOG",
// a length-delimited LogHeader, then length-delimited LogRecords.
#pragma once

#include <fstream>
#include <memory>
#include <string>

#include <google/protobuf/io/zero_copy_stream_impl.h>

#include "core/common/status.h"
#include "fleetslam/v1/log.pb.h"

namespace fleetslam {

inline constexpr char kLogMagic[] = "FLSLMLOG";
inline constexpr uint32_t kLogFormatVersion = 1;

class LogWriter {
 public:
  // Creates (truncates) `path` and writes the header; format_version is set by the writer.
  static StatusOr<std::unique_ptr<LogWriter>> Create(const std::string& path, v1::LogHeader header);
  Status Append(const v1::LogRecord& record);
  Status Close();
  ~LogWriter();

 private:
  LogWriter(std::string path, std::ofstream out) : path_(std::move(path)), out_(std::move(out)) {}
  std::string path_;
  std::ofstream out_;
};

class LogReader {
 public:
  static StatusOr<std::unique_ptr<LogReader>> Open(const std::string& path);
  const v1::LogHeader& header() const { return header_; }
  // Reads the next record: true with *record set, false at the end of the file or on error (then status()
  // says what is wrong, naming the record's index).
  bool Next(v1::LogRecord* record);
  const Status& status() const { return status_; }
  uint64_t records_read() const { return records_read_; }

 private:
  LogReader() = default;
  std::string path_;
  std::ifstream in_;
  std::unique_ptr<google::protobuf::io::IstreamInputStream> raw_;
  v1::LogHeader header_;
  Status status_;
  uint64_t records_read_ = 0;
};

}  // namespace fleetslam
