// fleetslam-server: the gRPC SLAM service.
//
//   fleetslam-server --config config/server.yaml [--listen HOST:PORT] [--ready-file PATH] [--state-dir DIR]
//                    [--durability log|none] [--load-state FILE]
//                    [--tls-cert F --tls-key F [--tls-client-ca F]] [--tokens FILE] [--insecure]
//                    [--metrics-listen HOST:PORT]
//
// Transport (docs/security.md): TLS with the server certificate and key of server.tls (mutual TLS with
// client_ca_file: every client presents a certificate of that CA), or plain text only with server.insecure:
// true, logged as a warning. Neither: the server does not start. Callers are authenticated by the tokens file
// (server.tokens_file: bearer tokens, or a mutual-TLS certificate's name) and their role decides what they may
// call; without a tokens file (only with insecure: true) every caller is the operator. SIGHUP reloads the tokens
// file (a bad file keeps the one in use, and the log says why).
// Start: with server.durability `log` (the default), the durable store under state_dir is opened and
// recovered (checkpoints restored, the log replayed) before the port is opened (docs/durability.md).
// SIGTERM / SIGINT: stop accepting, let in-flight RPCs and queued processing finish (up to
// server.shutdown_grace_s), checkpoint settled maps, exit 0. SIGKILL loses nothing acknowledged.
// Metrics: with server.metrics_listen (--metrics-listen), Prometheus text on http://HOST:PORT/metrics
// (server/metrics.h, docs/operations.md): plain HTTP without authentication, for loopback or a private network.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <prometheus/exposer.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include "api/durable_ingest.h"
#include "api/recovery.h"
#include "api/state_file.h"
#include "core/config/server_config.h"
#include "core/engine/fleet_engine.h"
#include "core/store/sqlite_store.h"
#include "server/fleetslam_service.h"
#include "server/json_log_formatter.h"

namespace {

// Waits for SIGTERM / SIGINT (returned); every SIGHUP on the way reloads the tokens file.
int WaitForSignal(fleetslam::AccessGuard* guard, const std::string& tokens_file) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  for (;;) {
    int sig = 0;
    sigwait(&set, &sig);
    if (sig != SIGHUP) return sig;
    if (tokens_file.empty()) {
      spdlog::warn("SIGHUP: no server.tokens_file to reload");
      continue;
    }
    const fleetslam::Status reloaded = guard->Reload();
    if (reloaded.ok()) {
      spdlog::info("SIGHUP: tokens file {} reloaded ({} principals)", tokens_file, guard->ToStatusProto().principals());
    } else {
      spdlog::error("SIGHUP: {}", reloaded.ToString());
    }
  }
}

// The durable store (server.durability: log) and what the start recovered from it. A store that cannot be
// opened does not stop the server: queries work, and every write answers why (UNAVAILABLE naming the file).
struct Durability {
  std::unique_ptr<fleetslam::SqliteStore> store;
  std::unique_ptr<fleetslam::DurableIngest> ingest;
  fleetslam::v1::RecoveryReport recovery;
};

Durability OpenDurability(const fleetslam::ServerOptions& options, fleetslam::FleetEngine* engine) {
  Durability d;
  fleetslam::SqliteStoreOptions store_options;
  store_options.path = options.state_dir + "/" + options.store_file;
  store_options.max_size_bytes = static_cast<uint64_t>(options.store_max_mb) * 1024 * 1024;
  std::vector<fleetslam::StoreCorruption> damage;
  auto store = fleetslam::SqliteStore::Open(store_options, &damage);
  if (!store.ok()) {
    spdlog::error("durable store: {}; the server takes no data until it can be opened", store.status().ToString());
    d.ingest = std::make_unique<fleetslam::DurableIngest>(nullptr, store.status(), fleetslam::GroupCommitOptions{});
    return d;
  }
  d.store = std::move(*store);
  const fleetslam::RecoveryResult recovered =
      fleetslam::Recover(*d.store, engine, std::chrono::milliseconds(options.processing_timeout_ms), damage);
  d.recovery = recovered.report;
  d.ingest = std::make_unique<fleetslam::DurableIngest>(d.store.get(), fleetslam::Status::Ok(),
                                                        fleetslam::GroupCommitOptions{});
  for (const auto& [vehicle_id, seq] : recovered.stored_seq) d.ingest->SetRecovered(vehicle_id, seq);
  for (const std::string& map_id : recovered.maps_checkpoint_current) d.ingest->SetCheckpointCurrent(map_id);
  spdlog::info("durable store {}: recovered {} vehicle(s), {} map(s) from checkpoints, {} record(s) replayed "
               "({} messages) in {:.2f} s, {} problem(s)",
               d.store->Describe(), d.recovery.vehicles_recovered(), d.recovery.maps_restored(),
               d.recovery.records_replayed(), d.recovery.messages_replayed(), d.recovery.duration_s(),
               d.recovery.problems_size());
  return d;
}

// The server's credentials from server.tls, or plain text (insecure: true, checked by CheckTransportSecurity).
fleetslam::StatusOr<std::shared_ptr<grpc::ServerCredentials>> TransportCredentials(
    const fleetslam::ServerOptions& options) {
  if (!options.tls.enabled()) return grpc::InsecureServerCredentials();
  const auto read = [](const std::string& key, const std::string& path) -> fleetslam::StatusOr<std::string> {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    if (in) text << in.rdbuf();
    if (!in || text.str().empty()) {
      return fleetslam::FailedPrecondition("server.tls." + key + ": " + path + " cannot be read or is empty");
    }
    return text.str();
  };
  FLEETSLAM_ASSIGN_OR_RETURN(const std::string cert, read("cert_file", options.tls.cert_file));
  FLEETSLAM_ASSIGN_OR_RETURN(const std::string key, read("key_file", options.tls.key_file));
  grpc::SslServerCredentialsOptions ssl(options.tls.mutual()
                                            ? GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY
                                            : GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  ssl.pem_key_cert_pairs.push_back({key, cert});
  if (options.tls.mutual()) {
    FLEETSLAM_ASSIGN_OR_RETURN(ssl.pem_root_certs, read("client_ca_file", options.tls.client_ca_file));
  }
  return grpc::SslServerCredentials(ssl);
}

std::string HostOf(const std::string& address) {
  const auto colon = address.rfind(':');
  return colon == std::string::npos ? address : address.substr(0, colon);
}

}  // namespace

int main(int argc, char** argv) {
  // Block the termination signals in every thread (gRPC's included); one waits for them with sigwait.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);

  CLI::App app{"fleetslam-server: radar SLAM backend for vehicle fleets (gRPC API fleetslam.v1)"};
  std::string config_path = "config/server.yaml";
  std::string listen;
  std::string ready_file;
  std::string load_state;
  std::string state_dir;
  std::string durability_mode;
  app.add_option("--config", config_path, "server configuration YAML")->capture_default_str();
  app.add_option("--listen", listen, "HOST:PORT to listen on (overrides server.listen; port 0 = any free port)");
  app.add_option("--ready-file", ready_file, "write the bound HOST:PORT to this file once serving");
  app.add_option("--state-dir", state_dir, "directory of saved states (overrides server.state_dir)");
  app.add_option("--durability", durability_mode, "log | none (overrides server.durability)")
      ->check(CLI::IsMember({"log", "none"}));
  app.add_option("--load-state", load_state, "load a saved state (SaveState) before serving")->check(CLI::ExistingFile);
  fleetslam::TlsOptions tls;
  bool insecure = false;
  app.add_option("--tls-cert", tls.cert_file, "server certificate chain, PEM (overrides server.tls.cert_file)")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", tls.key_file, "the certificate's private key, PEM (overrides server.tls.key_file)")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-client-ca", tls.client_ca_file,
                 "mutual TLS: clients must present a certificate of this CA, PEM (overrides server.tls.client_ca_file)")
      ->check(CLI::ExistingFile);
  app.add_flag("--insecure", insecure, "serve plain text (server.insecure: true); not with TLS");
  std::string tokens_file;
  app.add_option("--tokens", tokens_file, "tokens file: principals, roles, token hashes (overrides server.tokens_file; "
                                          "fleetslam token add); SIGHUP reloads it")
      ->check(CLI::ExistingFile);
  std::string metrics_listen;
  app.add_option("--metrics-listen", metrics_listen,
                 "HOST:PORT of the Prometheus endpoint /metrics, plain HTTP without auth (overrides "
                 "server.metrics_listen; port 0 = any free port, logged)");
  app.set_version_flag("--version", FLEETSLAM_VERSION);
  CLI11_PARSE(app, argc, argv);

  auto config = fleetslam::LoadServerConfig(config_path);
  if (!config.ok()) {
    std::fprintf(stderr, "fleetslam-server: %s\n", config.status().ToString().c_str());
    return 2;
  }
  if (!listen.empty()) config->server.listen_address = listen;
  if (!state_dir.empty()) config->server.state_dir = state_dir;
  if (!durability_mode.empty()) config->server.durability = durability_mode;
  if (tls.enabled() || !tls.client_ca_file.empty()) {
    config->server.tls = tls;  // the command line's TLS replaces the file's as a whole
    config->server.insecure = false;
  }
  if (insecure) config->server.insecure = true;
  if (!tokens_file.empty()) config->server.tokens_file = tokens_file;
  if (!metrics_listen.empty()) config->server.metrics_listen = metrics_listen;
  if (const fleetslam::Status secure = fleetslam::CheckTransportSecurity(config->server); !secure.ok()) {
    std::fprintf(stderr, "fleetslam-server: %s\n", secure.ToString().c_str());
    return 2;
  }
  auto credentials = TransportCredentials(config->server);
  if (!credentials.ok()) {
    std::fprintf(stderr, "fleetslam-server: %s\n", credentials.status().ToString().c_str());
    return 2;
  }
  std::string shutdown_state;
  if (!config->server.save_state_on_shutdown.empty()) {
    auto path = fleetslam::ResolveStatePath(config->server.state_dir, config->server.save_state_on_shutdown);
    if (!path.ok()) {
      std::fprintf(stderr, "fleetslam-server: server.save_state_on_shutdown: %s\n", path.status().ToString().c_str());
      return 2;
    }
    shutdown_state = *path;
  }
  fleetslam::ConfigureServerLog(config->server.log_format, config->server.log_level);
  fleetslam::AccessGuard::Options access;
  access.transport = config->server.tls.enabled() ? (config->server.tls.mutual() ? "mutual_tls" : "tls") : "plain_text";
  access.mutual_tls = config->server.tls.mutual();
  access.tokens_file = config->server.tokens_file;
  auto guard = fleetslam::AccessGuard::Create(access);
  if (!guard.ok()) {
    std::fprintf(stderr, "fleetslam-server: %s\n", guard.status().ToString().c_str());
    return 2;
  }
  if (access.tokens_file.empty()) {
    spdlog::warn("no server.tokens_file: every caller is the operator (plain text only; docs/security.md)");
  } else {
    spdlog::info("tokens file {}: {} principals", access.tokens_file, (*guard)->ToStatusProto().principals());
  }

  // The metrics endpoint is bound first: an address that cannot be bound stops the start before anything runs.
  std::unique_ptr<prometheus::Exposer> exposer;
  if (!config->server.metrics_listen.empty()) {
    try {
      exposer = std::make_unique<prometheus::Exposer>(config->server.metrics_listen, /*num_threads=*/2);
    } catch (const std::exception& e) {
      spdlog::error("server.metrics_listen {}: cannot listen: {}", config->server.metrics_listen, e.what());
      return 1;
    }
    const std::vector<int> ports = exposer->GetListeningPorts();
    spdlog::info("metrics on http://{}:{}/metrics: plain HTTP without authentication (docs/security.md)",
                 HostOf(config->server.metrics_listen), ports.empty() ? 0 : ports.front());
  }

  fleetslam::FleetEngine engine(config->engine);
  Durability durability;
  if (config->server.durability == "log") {
    durability = OpenDurability(config->server, &engine);
  } else {
    spdlog::warn("server.durability is none: acknowledged data lives in memory only until a SaveState");
  }
  if (!load_state.empty()) {
    auto state = fleetslam::ReadStateFile(load_state);
    const fleetslam::Status restored =
        state.ok() ? engine.RestoreState(std::move(*state)) : state.status();
    if (restored.code() == fleetslam::StatusCode::kAlreadyExists && durability.recovery.maps_restored() > 0) {
      spdlog::warn("--load-state {}: {} (recovered from the durable store already)", load_state, restored.ToString());
    } else if (!restored.ok()) {
      spdlog::error("--load-state {}: {}", load_state, restored.ToString());
      return 1;
    } else {
      spdlog::info("loaded state {}", load_state);
      if (durability.store) {
        const auto round = durability.ingest->CheckpointSettledMaps(engine);
        if (!round.ok()) spdlog::warn("--load-state {}: not checkpointed yet: {}", load_state, round.status().ToString());
      }
    }
  }
  fleetslam::FleetSlamService service(&engine, config->server, durability.ingest.get(), durability.recovery,
                                     guard->get());
  if (durability.ingest) {
    durability.ingest->StartCheckpoints(&engine, std::chrono::seconds(config->server.checkpoint_interval_s));
  }
  // The service's metrics are served before the gRPC port opens, so a server that says it is ready is scrapable.
  if (exposer) exposer->RegisterCollectable(service.metrics());
  // A scrape reads the engine: the endpoint stops (its threads joined) before the service and the engine go,
  // whichever way main returns.
  struct StopExposer {
    std::unique_ptr<prometheus::Exposer>* exposer;
    ~StopExposer() { exposer->reset(); }
  } stop_exposer{&exposer};

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int bound_port = 0;
  builder.AddListeningPort(config->server.listen_address, *credentials, &bound_port);
  builder.SetMaxReceiveMessageSize(config->server.max_message_bytes);
  // Keepalive and idle (server.keepalive_time_s, keepalive_timeout_s, max_connection_idle_s; docs/security.md).
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, config->server.keepalive_time_s * 1000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, config->server.keepalive_timeout_s * 1000);
  if (config->server.max_connection_idle_s > 0) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_IDLE_MS, config->server.max_connection_idle_s * 1000);
  }
  builder.SetMaxSendMessageSize(config->server.max_message_bytes);
  grpc::ResourceQuota quota("fleetslam");
  quota.SetMaxThreads(config->server.grpc_threads);
  builder.SetResourceQuota(quota);
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || bound_port == 0) {
    spdlog::error("cannot listen on {}", config->server.listen_address);
    return 1;
  }
  const std::string bound = HostOf(config->server.listen_address) + ":" + std::to_string(bound_port);
  if (auto* health = server->GetHealthCheckService()) health->SetServingStatus(true);
  if (!ready_file.empty()) {
    const std::string tmp = ready_file + ".tmp";
    std::ofstream(tmp) << bound << "\n";
    std::rename(tmp.c_str(), ready_file.c_str());  // atomic: readers never see a partial address
  }
  spdlog::info("fleetslam-server {} serving on {} ({}, {} worker threads)", FLEETSLAM_VERSION, bound,
               config->server.tls.enabled() ? (config->server.tls.mutual() ? "mutual TLS" : "TLS") : "plain text",
               engine.worker_threads());
  if (!config->server.tls.enabled()) {
    spdlog::warn("server.insecure: serving plain text on {}: anyone who reaches the port can read and send "
                 "everything (docs/security.md)", bound);
  }

  const int sig = WaitForSignal(guard->get(), access.tokens_file);
  spdlog::info("received signal {}: draining", sig);
  if (auto* health = server->GetHealthCheckService()) health->SetServingStatus(false);
  service.BeginShutdown();
  engine.BeginShutdown();
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(config->server.shutdown_grace_s));
  server->Wait();
  if (durability.ingest) {
    // What is still queued is committed, and settled maps are checkpointed (their log cut) before exit.
    for (const auto& v : engine.ListVehicles("")) {
      const auto waited = engine.WaitProcessed(v.vehicle_id, std::chrono::seconds(config->server.shutdown_grace_s));
      if (!waited.ok()) spdlog::warn("checkpoint on shutdown: {}", waited.status().ToString());
    }
    durability.ingest->StopCheckpoints();
    const auto flushed = durability.ingest->Flush(std::chrono::seconds(config->server.shutdown_grace_s));
    if (!flushed.ok()) spdlog::error("durable store: {}", flushed.ToString());
  }
  if (!shutdown_state.empty()) {
    // Everything accepted is processed first, so the file holds every acknowledged message's effect.
    for (const auto& v : engine.ListVehicles("")) {
      const auto waited = engine.WaitProcessed(v.vehicle_id, std::chrono::seconds(config->server.shutdown_grace_s));
      if (!waited.ok()) spdlog::warn("saving state: {}", waited.status().ToString());
    }
    const auto saved = fleetslam::SaveEngineState(engine.CaptureState(), shutdown_state, FLEETSLAM_VERSION);
    if (!saved.ok()) {
      spdlog::error("saving state to {}: {}", shutdown_state, saved.status().ToString());
      return 1;
    }
    spdlog::info("state saved to {} ({} bytes)", shutdown_state, saved->bytes());
  }
  spdlog::info("stopped");
  return 0;  // the engine's destructor processes what is still queued
}
