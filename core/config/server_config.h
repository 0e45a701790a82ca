// The server's configuration (config/server.yaml): every key is documented in that file.
#pragma once

#include <cstdint>
#include <string>

#include "core/common/status.h"
#include "core/engine/engine_options.h"
#include "core/security/principal_limits.h"

namespace fleetslam {

// Transport security (docs/security.md): the server's certificate chain and key (PEM files), and the CA that
// client certificates must chain to (mutual TLS; empty: no client certificates asked for).
struct TlsOptions {
  std::string cert_file;
  std::string key_file;
  std::string client_ca_file;
  bool enabled() const { return !cert_file.empty() || !key_file.empty(); }
  bool mutual() const { return !client_ca_file.empty(); }
};

struct ServerOptions {
  std::string listen_address = "127.0.0.1:50051";  // HOST:PORT; port 0 picks a free port
  TlsOptions tls;                                  // server.tls
  bool insecure = false;                           // plain text allowed (only when tls is not configured)
  std::string tokens_file;                         // bearer tokens, roles, scopes (core/security/token_store.h)
  int ack_every = 32;                              // Ingest acknowledges at least every N messages
  int ack_interval_ms = 10;                        // ... and once its oldest unacknowledged message is this old (0: off)
  int max_message_bytes = 64 * 1024 * 1024;        // gRPC receive limit per message
  int grpc_threads = 16;                           // upper bound on concurrently served RPCs
  int shutdown_grace_s = 30;                       // how long SIGTERM waits for in-flight work
  int processing_timeout_ms = 120000;              // how long a final ack / FinishTrajectory waits for processing
  int subscriber_queue = 256;                      // updates buffered per subscriber before dropping the oldest
  std::string log_level = "info";                  // trace, debug, info, warn, error
  // text: spdlog's lines; json: one JSON object per line (time, level, logger, message, thread;
  // server/json_log_formatter.h, docs/operations.md)
  std::string log_format = "text";
  std::string state_dir = "state";                 // SaveState / LoadState paths are relative to it
  std::string save_state_on_shutdown;              // relative to state_dir; empty = do not save on SIGTERM
  // Durable ingest (docs/durability.md): `log` commits every accepted message to the store before it is
  // acknowledged (IngestAck.last_stored_seq) and recovers from it on start; `none` keeps data in memory only.
  std::string durability = "log";
  std::string store_file = "fleetslam.db";         // the SQLite store, relative to state_dir
  int store_max_mb = 0;                            // the store's size limit (RESOURCE_EXHAUSTED beyond); 0 = none
  int checkpoint_interval_s = 60;                  // how often settled maps are checkpointed (and their log cut)
  int commit_wait_ms = 1000;                       // how long an acknowledgement waits for its commit
  // HOST:PORT of the Prometheus endpoint (plain HTTP, no auth: loopback or a private network;
  // docs/operations.md); empty = no metrics endpoint.
  std::string metrics_listen;
  // What one caller may take (server.limits; core/security/principal_limits.h, docs/security.md "Limits").
  PrincipalLimitOptions limits;
  // HTTP/2 keepalive: the server pings a connection silent for keepalive_time_s and drops it when no answer
  // comes within keepalive_timeout_s (a vanished client's streams end instead of lingering); a connection
  // without any call for max_connection_idle_s is closed (clients reconnect by themselves); 0: never.
  int keepalive_time_s = 60;
  int keepalive_timeout_s = 20;
  int max_connection_idle_s = 600;
};

struct ServerConfig {
  ServerOptions server;
  EngineOptions engine;
};

// Parses YAML text; `file` names it in error messages. Unknown keys and out-of-range values are errors.
StatusOr<ServerConfig> ParseServerConfig(const std::string& yaml_text, const std::string& file);
StatusOr<ServerConfig> LoadServerConfig(const std::string& path);

// How the server may listen, once the command line has overridden the file: TLS (cert and key both) or
// `insecure: true` (plain text), not both and not neither; a client CA needs TLS; TLS needs a tokens file
// (without one only `insecure: true` may serve, and every caller is then the operator; docs/security.md).
// FAILED_PRECONDITION naming the keys otherwise.
Status CheckTransportSecurity(const ServerOptions& options);

}  // namespace fleetslam
