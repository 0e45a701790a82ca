// For the harnesses of fuzz/ that parse protobuf: DeterministicBytes(message), a message's bytes with map entries
// in key order, to compare messages bit for bit (NaN included, which MessageDifferencer would call unequal); and
// SilenceProtobufLogs(), for LLVMFuzzerInitialize: protobuf's ERROR lines for every string field with invalid
// UTF-8 (a parse that fails, as it should) would otherwise take most of a run's time and output.
#pragma once

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/message_lite.h>
#include <google/protobuf/stubs/logging.h>

#include <string>

inline std::string DeterministicBytes(const google::protobuf::MessageLite& message) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    message.SerializeToCodedStream(&coded);
  }
  return bytes;
}

inline void SilenceProtobufLogs() { google::protobuf::SetLogHandler(nullptr); }
