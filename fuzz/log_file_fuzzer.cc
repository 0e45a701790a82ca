// The log file reader (client/log_file.h, what `fleetslam replay` and `run` read): the bytes as a log
// (magic, LogHeader, LogRecords) through LogReader::FromStream, every header vehicle through FromProto and
// ValidateVehicleDescription, every record's message through FromProto and, for a vehicle of the header,
// ValidateSensorMessage against its rig (as replay and the offline runner take them in).
// Checks that nothing crashes, hangs or allocates without bound, and that the reader's records, written back
// in the log format, read back as the same header and records.
#include <google/protobuf/util/delimited_message_util.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "api/translate.h"
#include "client/log_file.h"
#include "core/sensor/message_validation.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/proto_bytes.h"

namespace {

using namespace fleetslam;

constexpr int kMaxRecords = 100000;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  SilenceProtobufLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  auto reader = LogReader::FromStream(std::make_unique<std::istringstream>(bytes), "fuzz.log");
  if (!reader.ok()) return 0;
  const v1::LogHeader header = (*reader)->header();
  std::map<std::string, SensorRig> rigs;
  for (const v1::Vehicle& vehicle : header.vehicles()) {
    StatusOr<VehicleDescription> description = FromProto(vehicle);
    if (description.ok() && ValidateVehicleDescription(*description).ok()) {
      rigs[description->vehicle_id] = description->rig;
    }
  }
  static const MessageLimits limits;
  std::vector<v1::LogRecord> records;
  v1::LogRecord record;
  while (static_cast<int>(records.size()) < kMaxRecords && (*reader)->Next(&record)) {
    records.push_back(record);
    StatusOr<SensorMessage> message = FromProto(record.message());
    if (!message.ok()) continue;
    const auto rig = rigs.find(record.vehicle_id());
    if (rig != rigs.end()) (void)ValidateSensorMessage(rig->second, *message, limits);
  }
  FUZZ_CHECK((*reader)->records_read() == records.size(), "records_read() differs from the records returned");
  if (static_cast<int>(records.size()) == kMaxRecords) return 0;

  // What was read, written in the log format and read again: the same header and records.
  std::ostringstream out;
  out.write(kLogMagic, 8);
  FUZZ_CHECK(google::protobuf::util::SerializeDelimitedToOstream(header, &out), "header does not serialise");
  for (const v1::LogRecord& r : records) {
    FUZZ_CHECK(google::protobuf::util::SerializeDelimitedToOstream(r, &out), "record does not serialise");
  }
  auto again = LogReader::FromStream(std::make_unique<std::istringstream>(out.str()), "rewritten.log");
  FUZZ_CHECK(again.ok(), "the rewritten log does not open: " + again.status().ToString());
  FUZZ_CHECK(DeterministicBytes((*again)->header()) == DeterministicBytes(header), "the header differs");
  std::size_t n = 0;
  while ((*again)->Next(&record)) {
    FUZZ_CHECK(n < records.size(), "the rewritten log has more records");
    FUZZ_CHECK(DeterministicBytes(record) == DeterministicBytes(records[n]), "record " + std::to_string(n) + " differs");
    ++n;
  }
  FUZZ_CHECK((*again)->status().ok(), "the rewritten log fails: " + (*again)->status().ToString());
  FUZZ_CHECK(n == records.size(), "the rewritten log has fewer records");
  return 0;
}
