#include "client/log_file.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/util/delimited_message_util.h>

#include <cstring>

namespace fleetslam {

StatusOr<std::unique_ptr<LogWriter>> LogWriter::Create(const std::string& path, v1::LogHeader header) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Unavailable("cannot create log " + path + ": " + std::strerror(errno));
  out.write(kLogMagic, 8);
  header.set_format_version(kLogFormatVersion);
  if (!google::protobuf::util::SerializeDelimitedToOstream(header, &out)) {
    return Unavailable("writing the header of " + path + " failed");
  }
  return std::unique_ptr<LogWriter>(new LogWriter(path, std::move(out)));
}

Status LogWriter::Append(const v1::LogRecord& record) {
  if (!google::protobuf::util::SerializeDelimitedToOstream(record, &out_)) {
    return Unavailable("writing a record to " + path_ + " failed");
  }
  return Status::Ok();
}

Status LogWriter::Close() {
  out_.flush();
  const bool good = out_.good();
  out_.close();
  return good ? Status::Ok() : Unavailable("flushing " + path_ + " failed");
}

LogWriter::~LogWriter() {
  if (out_.is_open()) out_.close();
}

StatusOr<std::unique_ptr<LogReader>> LogReader::Open(const std::string& path) {
  auto in = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*in) return NotFound("cannot open log " + path + ": " + std::strerror(errno));
  return FromStream(std::move(in), path);
}

StatusOr<std::unique_ptr<LogReader>> LogReader::FromStream(std::unique_ptr<std::istream> in, const std::string& name) {
  std::unique_ptr<LogReader> reader(new LogReader());
  reader->path_ = name;
  reader->in_ = std::move(in);
  char magic[8] = {};
  reader->in_->read(magic, 8);
  if (reader->in_->gcount() != 8 || std::memcmp(magic, kLogMagic, 8) != 0) {
    return InvalidArgument(name + " is not a fleetslam log (bad magic; expected \"FLSLMLOG\")");
  }
  reader->raw_ = std::make_unique<google::protobuf::io::IstreamInputStream>(reader->in_.get());
  bool clean_eof = false;
  if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&reader->header_, reader->raw_.get(), &clean_eof)) {
    return InvalidArgument(name + ": the log header is truncated or corrupt");
  }
  if (reader->header_.format_version() != kLogFormatVersion) {
    return InvalidArgument(name + ": log format version " + std::to_string(reader->header_.format_version()) +
                           " is not supported (this build reads version " + std::to_string(kLogFormatVersion) + ")");
  }
  return reader;
}

bool LogReader::Next(v1::LogRecord* record) {
  if (!status_.ok()) return false;
  bool clean_eof = false;
  record->Clear();  // ParseDelimited* merges into the message
  if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(record, raw_.get(), &clean_eof)) {
    if (!clean_eof) {
      status_ = InvalidArgument(path_ + ": record " + std::to_string(records_read_) + " is truncated or corrupt");
    }
    return false;
  }
  ++records_read_;
  return true;
}

StatusOr<LogExtent> ScanLog(const std::string& path) {
  FLEETSLAM_ASSIGN_OR_RETURN(std::unique_ptr<LogReader> reader, LogReader::Open(path));
  LogExtent extent;
  v1::LogRecord record;
  while (reader->Next(&record)) {
    const int64_t stamp_ns = record.message().stamp_ns();
    if (extent.records == 0 || stamp_ns < extent.first_stamp_ns) extent.first_stamp_ns = stamp_ns;
    if (extent.records == 0 || stamp_ns > extent.last_stamp_ns) extent.last_stamp_ns = stamp_ns;
    ++extent.records;
  }
  FLEETSLAM_RETURN_IF_ERROR(reader->status());
  return extent;
}

}  // namespace fleetslam
