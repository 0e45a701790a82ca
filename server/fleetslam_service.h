// The gRPC service: translates fleetslam.v1 requests into engine calls (EngineInterface, which FleetEngine
// implements and a unit test fakes) and engine answers back into responses. It holds no SLAM logic; each RPC
// is a short method (ingest and subscribe, which are streams, live in their own files).
//
// Threads: the unary RPCs are gRPC's synchronous API (server.grpc_threads); the two streams, Ingest and
// Subscribe, are its callback API (ingest_reactor.cc, subscribe_reactor.cc), so an open stream holds no thread:
// how many are open at once is bounded by server.limits and memory. What a stream has to wait for is waited on
// by one StreamWaiter thread (stream_waiter.h).
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <set>
#include <memory>
#include <string>

#include <grpcpp/support/byte_buffer.h>

#include "api/durable_ingest.h"
#include "server/access_guard.h"
#include "server/metrics.h"
#include "server/stream_waiter.h"
#include "core/config/server_config.h"
#include "core/engine/engine_interface.h"
#include "core/security/authorization.h"
#include "core/security/principal_limits.h"
#include "fleetslam/v1/service.grpc.pb.h"

namespace fleetslam {

class IngestReactor;
class SubscribeReactor;

// The generated service with Ingest as a raw-frame callback method (a frame that does not parse ends the stream
// with an error, ingest_reactor.cc says why) and Subscribe as a callback method.
using FleetSlamServiceBase =
    v1::FleetSlam::WithRawCallbackMethod_Ingest<v1::FleetSlam::WithCallbackMethod_Subscribe<v1::FleetSlam::Service>>;

class FleetSlamService final : public FleetSlamServiceBase {
 public:
  // `durable`: the durable store's writer (server.durability: log), null for `none`; `recovery`: what the
  // start recovered from it (GetStatus reports both). `guard`: who may call what (docs/security.md): every RPC
  // asks it first, and nothing of a refused call reaches the engine; null: every caller is the operator.
  FleetSlamService(EngineInterface* engine, const ServerOptions& options, DurableIngest* durable = nullptr,
                   v1::RecoveryReport recovery = {}, AccessGuard* guard = nullptr);

  // The service's Prometheus metrics (server/metrics.h), counted whether or not server.metrics_listen serves them.
  const std::shared_ptr<ServerMetrics>& metrics() const { return metrics_; }

  // After this, new streams and data are refused with UNAVAILABLE and Subscribe streams end.
  void BeginShutdown();

  grpc::Status RegisterVehicle(grpc::ServerContext*, const v1::RegisterVehicleRequest*, v1::RegisterVehicleResponse*) override;
  grpc::Status ListVehicles(grpc::ServerContext*, const v1::ListVehiclesRequest*, v1::ListVehiclesResponse*) override;
  // The generated synchronous Ingest and Subscribe (which abort: gRPC never calls them once the callback
  // methods are marked) stay visible beside the callback ones.
  using FleetSlamServiceBase::Ingest;
  using FleetSlamServiceBase::Subscribe;
  // One vehicle's sensor stream, read as raw frames (ingest_reactor.cc).
  grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* Ingest(grpc::CallbackServerContext* context) override;
  grpc::Status GetPose(grpc::ServerContext*, const v1::GetPoseRequest*, v1::GetPoseResponse*) override;
  grpc::Status GetTrajectory(grpc::ServerContext*, const v1::GetTrajectoryRequest*, v1::GetTrajectoryResponse*) override;
  grpc::Status GetMap(grpc::ServerContext*, const v1::GetMapRequest*, v1::GetMapResponse*) override;
  grpc::Status GetRoadBoundaries(grpc::ServerContext*, const v1::GetRoadBoundariesRequest*,
                                 v1::GetRoadBoundariesResponse*) override;
  grpc::Status GetDynamicObjects(grpc::ServerContext*, const v1::GetDynamicObjectsRequest*,
                                 v1::GetDynamicObjectsResponse*) override;
  grpc::Status GetMergedView(grpc::ServerContext*, const v1::GetMergedViewRequest*, v1::GetMergedViewResponse*) override;
  grpc::Status GetStatus(grpc::ServerContext*, const v1::GetStatusRequest*, v1::GetStatusResponse*) override;
  grpc::ServerWriteReactor<v1::Update>* Subscribe(grpc::CallbackServerContext* context,
                                                  const v1::SubscribeRequest* request) override;
  grpc::Status FinishTrajectory(grpc::ServerContext*, const v1::FinishTrajectoryRequest*,
                                v1::FinishTrajectoryResponse*) override;
  grpc::Status RunFinalOptimization(grpc::ServerContext*, const v1::RunFinalOptimizationRequest*,
                                    v1::RunFinalOptimizationResponse*) override;
  grpc::Status ExportOctoMap(grpc::ServerContext*, const v1::ExportOctoMapRequest*, v1::ExportOctoMapResponse*) override;
  grpc::Status ExportPoseGraph(grpc::ServerContext*, const v1::ExportPoseGraphRequest*,
                               v1::ExportPoseGraphResponse*) override;
  grpc::Status SaveState(grpc::ServerContext*, const v1::SaveStateRequest*, v1::SaveStateResponse*) override;
  grpc::Status LoadState(grpc::ServerContext*, const v1::LoadStateRequest*, v1::LoadStateResponse*) override;

 private:
  friend class IngestReactor;
  friend class SubscribeReactor;

  // OK when the caller may do `action` on `target`; the guard's UNAUTHENTICATED / PERMISSION_DENIED otherwise.
  Status Allow(const grpc::ServerContextBase* context, Action action, const AccessTarget& target);
  AccessTarget VehicleTarget(const std::string& vehicle_id) const;
  static AccessTarget MapTarget(const std::string& map_id);
  void FillAck(const std::string& vehicle_id, v1::IngestAck* ack) const;
  // The map of a registered vehicle (empty when unknown).
  std::string MapOf(const std::string& vehicle_id) const;
  // Waits (server.commit_wait_ms) for a logged record; OK without a durable store.
  Status WaitStored(uint64_t ticket) const;
  // Ends every open Subscribe stream with UNAVAILABLE (subscribe_reactor.cc).
  void EndSubscriptions() FLEETSLAM_EXCLUDES(subscribers_mu_);
  // Held across an engine call that changes a vehicle and the logging of it (registration, each accepted
  // message, finish), so the log holds each vehicle's inputs in the order the engine took them: a message
  // accepted on a stream just before another RPC finished the trajectory is never logged after the finish.
  std::shared_ptr<Mutex> VehicleLogOrder(const std::string& vehicle_id) FLEETSLAM_EXCLUDES(log_order_mu_);

  EngineInterface* const engine_;  // not owned
  DurableIngest* const durable_;   // not owned; null: server.durability none
  AccessGuard* const guard_;       // not owned; null: no access control
  const std::shared_ptr<ServerMetrics> metrics_;
  const v1::RecoveryReport recovery_;
  const ServerOptions options_;
  const std::chrono::steady_clock::time_point start_time_ = std::chrono::steady_clock::now();
  std::atomic<bool> shutting_down_{false};
  PrincipalLimits limits_;
  Mutex log_order_mu_;
  std::map<std::string, std::shared_ptr<Mutex>> log_order_ FLEETSLAM_GUARDED_BY(log_order_mu_);
  // The open Subscribe streams, ended by BeginShutdown.
  Mutex subscribers_mu_;
  std::set<SubscribeReactor*> subscribers_ FLEETSLAM_GUARDED_BY(subscribers_mu_);
  // Declared last: destroyed first, its pending continuations run while everything above is still there.
  StreamWaiter waiter_;
};

}  // namespace fleetslam
