// HOST:PORT for a listening socket, checked before anything binds: `fleetslam web --listen` binds exactly
// there (never a wildcard it was not given).
#pragma once

#include <string>

#include "core/common/status.h"

namespace fleetslam::web {

struct ListenAddress {
  std::string host;  // "127.0.0.1", "localhost", "::1" (written [::1]:PORT), "0.0.0.0" when asked for
  int port = 0;      // 0 = any free port
};

// INVALID_ARGUMENT naming `option` for anything but HOST:PORT or [IPV6]:PORT with a port in 0..65535.
StatusOr<ListenAddress> ParseListenAddress(const std::string& text, const std::string& option);

}  // namespace fleetslam::web
