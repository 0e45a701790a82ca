// Reading and writing fleetslam logs (format: proto/fleetslam/v1/log.proto): the 8-byte magic "FLSLMLOG",
// a length-delimited LogHeader, then length-delimited LogRecords.
#pragma once

#include <fstream>
#include <istream>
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
  // A log from any stream (Open's file, a log in memory: fuzz/log_file_fuzzer.cc); `name` stands for the path
  // in error messages.
  static StatusOr<std::unique_ptr<LogReader>> FromStream(std::unique_ptr<std::istream> in, const std::string& name);
  const v1::LogHeader& header() const { return header_; }
  // Reads the next record: true with *record set, false at the end of the file or on error (then status()
  // says what is wrong, naming the record's index).
  bool Next(v1::LogRecord* record);
  const Status& status() const { return status_; }
  uint64_t records_read() const { return records_read_; }

 private:
  LogReader() = default;
  std::string path_;
  std::unique_ptr<std::istream> in_;
  std::unique_ptr<google::protobuf::io::IstreamInputStream> raw_;
  v1::LogHeader header_;
  Status status_;
  uint64_t records_read_ = 0;
};

// How many records a log holds and the stamps they span (one pass over the file): the totals of the progress
// line of `replay` and `run` (client/progress.h).
struct LogExtent {
  uint64_t records = 0;
  int64_t first_stamp_ns = 0;  // the smallest message stamp (0 for an empty log)
  int64_t last_stamp_ns = 0;   // the largest
  double span_s() const { return static_cast<double>(last_stamp_ns - first_stamp_ns) * 1e-9; }
};
StatusOr<LogExtent> ScanLog(const std::string& path);

}  // namespace fleetslam
