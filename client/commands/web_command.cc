// `fleetslam web`: the live web map (docs/clients.md "The live web map"). A client of the gRPC API like the
// other commands (any server the CLI reaches, with the same TLS and token options; a viewer with scope "*" is
// enough): it serves the embedded page and its endpoints over HTTP (client/web/web_server.h) and relays
// Subscribe to the pages as Server-Sent Events, until SIGINT / SIGTERM.
#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/web/listen_address.h"
#include "client/web/subscription_relay.h"
#include "client/web/update_fanout.h"
#include "client/web/web_api.h"
#include "client/web/web_server.h"

namespace fleetslam::cli {

int Web(const Global& g, const WebOptions& o) {
  const auto listen = web::ParseListenAddress(o.listen, "--listen");
  if (!listen.ok()) return Fail("web", listen.status()) + 1;
  if (o.threads < 2) return Fail("web", InvalidArgument("--threads: at least 2 (one for the events)")) + 1;
  // Blocked before any thread starts, so that only the sigwait below receives them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto client = ConnectOrReport(g);
  if (!client) return 1;
  web::UpdateFanout fanout;
  web::WebApi api(client.get());
  web::WebServer server(&api, &fanout, o.threads);
  if (const Status bound = server.Bind(*listen); !bound.ok()) return Fail("web --listen", bound);
  const std::string host = listen->host.find(':') != std::string::npos ? "[" + listen->host + "]" : listen->host;
  const std::string url = "http://" + host + ":" + std::to_string(server.port()) + "/";
  web::SubscriptionRelay relay(client.get(), &fanout);
  relay.Start();
  std::thread http([&server] { server.Run(); });
  if (!o.ready_file.empty()) {
    const std::string tmp = o.ready_file + ".tmp";
    std::ofstream(tmp) << url << "\n";
    std::rename(tmp.c_str(), o.ready_file.c_str());  // atomic: readers never see a partial address
  }
  if (g.json) PrintJson({{"url", url}, {"server", g.server}});
  else std::printf("web map of %s on %s (plain HTTP; Ctrl-C stops)\n", g.server.c_str(), url.c_str());
  std::fflush(stdout);

  int sig = 0;
  sigwait(&signals, &sig);
  fanout.Close();  // the pages' event streams end first, so the HTTP threads are free to stop
  server.Stop();
  http.join();
  relay.Stop();
  return 0;
}

}  // namespace fleetslam::cli
