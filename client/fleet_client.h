// A client library for the fleetslam.v1 API: what the CLI uses, and what a fleet gateway can use.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "core/common/status.h"
#include "fleetslam/v1/service.grpc.pb.h"

namespace fleetslam {

Status FromGrpcStatus(const grpc::Status& status);

// A restartable sequence of one vehicle's messages in seq order (a replay restarts it after a reconnect).
class MessageSource {
 public:
  virtual ~MessageSource() = default;
  virtual Status Restart() = 0;
  // False at the end (or on error: status()).
  virtual bool Next(v1::SensorMessage* message) = 0;
  virtual Status status() const = 0;
};

struct StreamOptions {
  uint64_t max_in_flight = 4096;  // messages sent but not yet acknowledged
  // Stream attempts on UNAVAILABLE / RESOURCE_EXHAUSTED (a server restarting, a full queue), resuming from the
  // server's last accepted seq each time. Between attempts: exponential backoff from backoff_initial to
  // backoff_max with full jitter (a random wait up to the step), so a fleet does not reconnect in lockstep.
  int max_attempts = 12;
  std::chrono::milliseconds backoff_initial{100};
  std::chrono::milliseconds backoff_max{5000};
  double rate = 0.0;              // 0 = as fast as the server takes it; 1 = real time (by stamp_ns); 2 = twice
  // When set, sent again before every reconnect (registration is idempotent): a server that restarted
  // without its durable store knows the vehicle again, and the stream starts over from its first message.
  std::optional<v1::RegisterVehicleRequest> registration;
};

struct StreamProgress {
  std::atomic<uint64_t> sent{0};
  std::atomic<uint64_t> acknowledged_seq{0};
  std::atomic<uint64_t> processed_seq{0};
  std::atomic<uint64_t> rejected{0};
  std::atomic<uint64_t> duplicates{0};
  std::atomic<int> reconnects{0};
};

struct StreamReport {
  // How the streaming ended: OK after the final ack, else the error of the last attempt. The counters below
  // hold either way (what the server acknowledged before the error).
  Status status;
  uint64_t sent = 0;
  uint64_t skipped_already_accepted = 0;
  uint64_t last_accepted_seq = 0;
  uint64_t last_processed_seq = 0;
  uint64_t last_stored_seq = 0;  // IngestAck.last_stored_seq: durable on the server
  bool durable = false;          // the server logs what it accepts (IngestAck.durable)
  // What the server acknowledged: the last stored seq when it is durable, else the last accepted one.
  uint64_t acknowledged_seq() const { return durable ? last_stored_seq : last_accepted_seq; }
  uint64_t duplicates = 0;
  int reconnects = 0;
  std::vector<v1::Rejection> rejections;
  // Acknowledgement latency of every message answered on the stream: from just before it was written to the
  // arrival of the first ack covering its seq (accepted or rejected), milliseconds, in seq order. The server
  // acknowledges every server.ack_every messages, so this includes the wait for the batch to fill.
  std::vector<float> ack_latency_ms;
};

// How a client reaches a secured server (docs/security.md). TLS is used when tls_ca_file or tls_cert_file is
// set: the server's certificate is verified against tls_ca_file (empty: the system's roots) and must name the
// host of the address (dev certs: 127.0.0.1 and localhost). tls_cert_file + tls_key_file: the client's own
// certificate for mutual TLS. `token`: sent as `authorization: Bearer <token>` on every call of the channel
// (also over plain text, to a server with server.insecure: true and a tokens file).
struct ConnectionOptions {
  std::string tls_ca_file;
  std::string tls_cert_file;
  std::string tls_key_file;
  std::string token;
  bool tls() const { return !tls_ca_file.empty() || !tls_cert_file.empty(); }
};

class FleetClient {
 public:
  // Connects to HOST:PORT, waiting up to `timeout` for the channel (and its TLS handshake). INVALID_ARGUMENT for
  // options that do not fit (a key without its certificate), NOT_FOUND for a file that cannot be read.
  static StatusOr<std::unique_ptr<FleetClient>> Connect(const std::string& address, std::chrono::milliseconds timeout,
                                                        const ConnectionOptions& connection = {});

  StatusOr<v1::RegisterVehicleResponse> RegisterVehicle(const v1::RegisterVehicleRequest& request);
  StatusOr<v1::ListVehiclesResponse> ListVehicles(const std::string& map_id);
  StatusOr<v1::GetStatusResponse> GetStatus();
  StatusOr<v1::GetPoseResponse> GetPose(const std::string& vehicle_id);
  StatusOr<v1::GetTrajectoryResponse> GetTrajectory(const std::string& vehicle_id);
  StatusOr<v1::GetDynamicObjectsResponse> GetDynamicObjects(const std::string& vehicle_id);
  StatusOr<v1::GetMapResponse> GetMap(const v1::GetMapRequest& request);
  StatusOr<v1::GetRoadBoundariesResponse> GetRoadBoundaries(const v1::GetRoadBoundariesRequest& request);
  StatusOr<v1::GetMergedViewResponse> GetMergedView(const std::string& ego_vehicle_id, double radius_m);
  StatusOr<v1::FinishTrajectoryResponse> FinishTrajectory(const std::string& vehicle_id);
  StatusOr<v1::RunFinalOptimizationResponse> RunFinalOptimization(const std::string& map_id);
  StatusOr<v1::ExportPoseGraphResponse> ExportPoseGraph(const std::string& map_id);
  StatusOr<v1::SaveStateResponse> SaveState(const std::string& path);
  StatusOr<v1::LoadStateResponse> LoadState(const std::string& path);
  // The map's OctoMap `.bt` file (empty map_id: kDefaultMapId).
  StatusOr<v1::ExportOctoMapResponse> ExportOctoMap(const std::string& map_id);
  // Subscribe: hands every update to `on_update` until it returns false (OK), the server ends the stream (its
  // status: UNAVAILABLE when it shuts down), or the connection fails. `on_live` is called once the server has
  // registered the subscription (every update after it is delivered); may be empty.
  Status Subscribe(const v1::SubscribeRequest& request, const std::function<bool(const v1::Update&)>& on_update,
                   const std::function<void()>& on_live = {});
  // The standard grpc.health.v1 check of the whole server: true when SERVING.
  StatusOr<bool> CheckHealth();

  // Streams a vehicle's messages through Ingest, honouring acknowledgements: at most max_in_flight messages
  // unacknowledged, resumes after the server's last accepted seq on reconnect, waits for the final ack
  // (everything processed). Rejected messages are reported, not retried. The report's status says whether it
  // completed; its counters say what was acknowledged either way.
  StreamReport StreamVehicle(const std::string& vehicle_id, MessageSource* source,
                                       const StreamOptions& options, StreamProgress* progress);

  v1::FleetSlam::Stub* stub() { return stub_.get(); }

 private:
  explicit FleetClient(std::shared_ptr<grpc::Channel> channel);
  StatusOr<bool> StreamOnce(const std::string& vehicle_id, MessageSource* source, const StreamOptions& options,
                            StreamProgress* progress, StreamReport* report);

  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::FleetSlam::Stub> stub_;
};

}  // namespace fleetslam
