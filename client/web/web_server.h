// The web map's HTTP server (cpp-httplib, Debian's libcpp-httplib-dev; only here): the embedded page
// (client/web/web_assets.h), the WebApi endpoints, and GET /api/events, the pages' Server-Sent Events from the
// UpdateFanout ("server", "pose", "map", and "update" for other kinds; a comment line every second keeps
// idle connections open). Binds exactly the address it is given. Plain HTTP: for loopback or a trusted network
// (docs/clients.md).
#pragma once

#include <memory>
#include <string>

#include "client/web/listen_address.h"
#include "client/web/update_fanout.h"
#include "client/web/web_api.h"
#include "core/common/status.h"

namespace httplib {
class Server;
}

namespace fleetslam::web {

class WebServer {
 public:
  // At most `threads` requests at once, each open page holding one for its events.
  WebServer(WebApi* api, UpdateFanout* fanout, int threads);
  ~WebServer();

  // UNAVAILABLE naming the address when it cannot be bound (in use, not an address of this machine).
  Status Bind(const ListenAddress& address);
  int port() const { return port_; }
  // Serves until Stop() (from another thread).
  void Run();
  void Stop();

 private:
  WebApi* api_;
  UpdateFanout* fanout_;
  std::unique_ptr<httplib::Server> http_;
  int port_ = 0;
};

}  // namespace fleetslam::web
