// fleetslam-server: the gRPC SLAM service.
//
//   fleetslam-server --config config/server.yaml [--listen HOST:PORT] [--ready-file PATH] [--state-dir DIR] [--load-state FILE]
//
// SIGTERM / SIGINT: stop accepting, let in-flight RPCs and queued processing finish (up to
// server.shutdown_grace_s), exit 0.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <fstream>
#include <thread>

#include "api/state_file.h"
#include "core/config/server_config.h"
#include "core/engine/fleet_engine.h"
#include "server/fleetslam_service.h"

namespace {

int WaitForSignal() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  int sig = 0;
  sigwait(&set, &sig);
  return sig;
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
  pthread_sigmask(SIG_BLOCK, &set, nullptr);

  CLI::App app{"fleetslam-server: radar SLAM backend for vehicle fleets (gRPC API fleetslam.v1)"};
  std::string config_path = "config/server.yaml";
  std::string listen;
  std::string ready_file;
  std::string load_state;
  std::string state_dir;
  app.add_option("--config", config_path, "server configuration YAML")->capture_default_str();
  app.add_option("--listen", listen, "HOST:PORT to listen on (overrides server.listen; port 0 = any free port)");
  app.add_option("--ready-file", ready_file, "write the bound HOST:PORT to this file once serving");
  app.add_option("--state-dir", state_dir, "directory of saved states (overrides server.state_dir)");
  app.add_option("--load-state", load_state, "load a saved state (SaveState) before serving")->check(CLI::ExistingFile);
  app.set_version_flag("--version", FLEETSLAM_VERSION);
  CLI11_PARSE(app, argc, argv);

  auto config = fleetslam::LoadServerConfig(config_path);
  if (!config.ok()) {
    std::fprintf(stderr, "fleetslam-server: %s\n", config.status().ToString().c_str());
    return 2;
  }
  if (!listen.empty()) config->server.listen_address = listen;
  if (!state_dir.empty()) config->server.state_dir = state_dir;
  std::string shutdown_state;
  if (!config->server.save_state_on_shutdown.empty()) {
    auto path = fleetslam::ResolveStatePath(config->server.state_dir, config->server.save_state_on_shutdown);
    if (!path.ok()) {
      std::fprintf(stderr, "fleetslam-server: server.save_state_on_shutdown: %s\n", path.status().ToString().c_str());
      return 2;
    }
    shutdown_state = *path;
  }
  spdlog::set_level(spdlog::level::from_str(config->server.log_level));

  fleetslam::FleetEngine engine(config->engine);
  if (!load_state.empty()) {
    auto state = fleetslam::ReadStateFile(load_state);
    const fleetslam::Status restored =
        state.ok() ? engine.RestoreState(std::move(*state)) : state.status();
    if (!restored.ok()) {
      spdlog::error("--load-state {}: {}", load_state, restored.ToString());
      return 1;
    }
    spdlog::info("loaded state {}", load_state);
  }
  fleetslam::FleetSlamService service(&engine, config->server);

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int bound_port = 0;
  builder.AddListeningPort(config->server.listen_address, grpc::InsecureServerCredentials(), &bound_port);
  builder.SetMaxReceiveMessageSize(config->server.max_message_bytes);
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
  spdlog::info("fleetslam-server {} serving on {} ({} worker threads)", FLEETSLAM_VERSION, bound,
               engine.worker_threads());

  const int sig = WaitForSignal();
  spdlog::info("received signal {}: draining", sig);
  if (auto* health = server->GetHealthCheckService()) health->SetServingStatus(false);
  service.BeginShutdown();
  engine.BeginShutdown();
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(config->server.shutdown_grace_s));
  server->Wait();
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
