// The state file reader (api/state_file.h, what LoadState and `fleetslam run --load-state` read): the bytes
// as a fleetslam.v1.StateFile through ParseStateFile (the parse and FromProto of ReadStateFile, without the
// file). Checks that nothing crashes, hangs or allocates without bound, and that an accepted state written
// back (ToProto) reads again, and that its second writing is the same bytes as its first (nothing changes
// once the reader has normalised what it took in).
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/state_file.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/proto_bytes.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  SilenceProtobufLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fleetslam;
  StatusOr<EngineState> state = ParseStateFile(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.state");
  if (!state.ok()) return 0;
  // ToProto stamps the file with the time of writing (saved_unix_ns): the same stamp for both writings.
  const auto written = [](const EngineState& s) {
    v1::StateFile file = ToProto(s, "fuzz");
    file.set_saved_unix_ns(1);
    return DeterministicBytes(file);
  };
  const std::string first = written(*state);
  StatusOr<EngineState> again = ParseStateFile(first, "rewritten.state");
  FUZZ_CHECK(again.ok(), "the rewritten state does not read: " + again.status().ToString());
  const std::string second = written(*again);
  FUZZ_CHECK(second == first, "the rewritten state reads back different");
  return 0;
}
