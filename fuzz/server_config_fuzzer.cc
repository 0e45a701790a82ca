// The server's YAML configuration reader (core/config/server_config.h, `fleetslam-server --config`): the bytes
// as config/server.yaml's text for ParseServerConfig, an accepted configuration then through
// CheckTransportSecurity as the server does.
// Checks that nothing crashes, hangs or allocates without bound, and that an accepted configuration is what the
// server relies on without checking again: EngineOptions::IsValid and PrincipalLimitOptions::IsValid hold
// (FleetEngine and the limits take them as valid), and the counts the server sizes things with are positive.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/config/server_config.h"
#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fleetslam;
  StatusOr<ServerConfig> config = ParseServerConfig(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  if (!config.ok()) return 0;
  std::string error;
  FUZZ_CHECK(config->engine.IsValid(&error), "accepted engine options are not valid: " + error);
  FUZZ_CHECK(config->server.limits.IsValid(&error), "accepted server.limits are not valid: " + error);
  const ServerOptions& s = config->server;
  FUZZ_CHECK(s.ack_every >= 1 && s.max_message_bytes >= 1 && s.grpc_threads >= 1 && s.subscriber_queue >= 1,
             "a count the server sizes with is not positive");
  (void)CheckTransportSecurity(s);
  return 0;
}
