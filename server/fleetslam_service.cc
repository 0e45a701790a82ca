#include "server/fleetslam_service.h"

#include <cmath>

#include "api/state_file.h"
#include "api/translate.h"
#include "core/io/map_image.h"
#include "server/grpc_status.h"

namespace fleetslam {

FleetSlamService::FleetSlamService(EngineInterface* engine, const ServerOptions& options, DurableIngest* durable,
                                   v1::RecoveryReport recovery, AccessGuard* guard)
    : engine_(engine),
      durable_(durable),
      guard_(guard),
      metrics_(std::make_shared<ServerMetrics>(engine, guard)),
      recovery_(std::move(recovery)),
      options_(options),
      limits_(options.limits) {}

std::string FleetSlamService::MapOf(const std::string& vehicle_id) const {
  for (const auto& v : engine_->ListVehicles("")) {
    if (v.vehicle_id == vehicle_id) return v.map_id;
  }
  return "";
}

std::shared_ptr<Mutex> FleetSlamService::VehicleLogOrder(const std::string& vehicle_id) {
  MutexLock lock(&log_order_mu_);
  std::shared_ptr<Mutex>& mu = log_order_[vehicle_id];
  if (!mu) mu = std::make_shared<Mutex>();
  return mu;
}

Status FleetSlamService::WaitStored(uint64_t ticket) const {
  if (!durable_ || ticket == 0) return Status::Ok();
  return durable_->WaitDurable(ticket, std::chrono::milliseconds(options_.commit_wait_ms));
}

void FleetSlamService::BeginShutdown() {
  shutting_down_ = true;
  EndSubscriptions();
}

Status FleetSlamService::Allow(const grpc::ServerContextBase* context, Action action, const AccessTarget& target) {
  if (!guard_) return Status::Ok();  // no guard (unit tests): every caller is the operator
  return guard_->Check(*context, action, target);
}

AccessTarget FleetSlamService::VehicleTarget(const std::string& vehicle_id) const {
  return AccessTarget{vehicle_id, "", [this](const std::string& id) { return MapOf(id); }};
}

AccessTarget FleetSlamService::MapTarget(const std::string& map_id) { return AccessTarget{"", map_id, nullptr}; }

grpc::Status FleetSlamService::RegisterVehicle(grpc::ServerContext* context, const v1::RegisterVehicleRequest* request,
                                               v1::RegisterVehicleResponse* response) {
  if (Status denied = Allow(context, Action::kRegisterVehicle, VehicleTarget(request->vehicle().vehicle_id())); !denied.ok()) return ToGrpcStatus(denied);
  const auto registration = FromProto(*request);
  if (!registration.ok()) return ToGrpcStatus(registration.status());
  if (durable_) {
    if (Status h = durable_->health(); !h.ok()) return ToGrpcStatus(h.WithContext("registration refused"));
  }
  uint64_t ticket = 0;
  StatusOr<RegisterOutcome> outcome = Unavailable("not registered");
  {
    const auto order = VehicleLogOrder(registration->vehicle.vehicle_id);
    MutexLock lock(order.get());
    outcome = engine_->RegisterVehicle(registration->vehicle, registration->map_origin);
    if (durable_ && outcome.ok() && outcome->created) {
      ticket = durable_->LogRegistration(*request, registration->vehicle.map_id);
    }
  }
  if (!outcome.ok()) return ToGrpcStatus(outcome.status());
  if (ticket > 0) {
    if (Status stored = WaitStored(ticket); !stored.ok()) {
      return ToGrpcStatus(stored.WithContext("vehicle \"" + registration->vehicle.vehicle_id +
                                             "\" registered, but its registration is not durable yet"));
    }
  }
  response->set_created(outcome->created);
  response->set_last_accepted_seq(outcome->last_accepted_seq);
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::ListVehicles(grpc::ServerContext* context, const v1::ListVehiclesRequest* request,
                                            v1::ListVehiclesResponse* response) {
  if (Status denied = Allow(context, Action::kListVehicles, MapTarget(request->map_id())); !denied.ok()) return ToGrpcStatus(denied);
  for (const auto& v : engine_->ListVehicles(request->map_id())) *response->add_vehicles() = ToProto(v);
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::GetPose(grpc::ServerContext* context, const v1::GetPoseRequest* request,
                                       v1::GetPoseResponse* response) {
  if (Status denied = Allow(context, Action::kGetPose, VehicleTarget(request->vehicle_id())); !denied.ok()) return ToGrpcStatus(denied);
  uint64_t last_processed_seq = 0;
  bool optimized = false;
  const auto pose = engine_->GetPose(request->vehicle_id(), &last_processed_seq, &optimized);
  if (!pose.ok()) return ToGrpcStatus(pose.status());
  response->set_stamp_ns(pose->stamp_ns);
  *response->mutable_t_world_vehicle() = ToProto(pose->T_world_vehicle);
  response->set_source(optimized ? v1::POSE_SOURCE_OPTIMIZED : v1::POSE_SOURCE_EKF);
  response->set_last_processed_seq(last_processed_seq);
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::GetTrajectory(grpc::ServerContext* context, const v1::GetTrajectoryRequest* request,
                                             v1::GetTrajectoryResponse* response) {
  if (Status denied = Allow(context, Action::kGetTrajectory, VehicleTarget(request->vehicle_id())); !denied.ok()) return ToGrpcStatus(denied);
  bool optimized = false;
  const auto trajectory = engine_->GetTrajectory(request->vehicle_id(), &optimized);
  if (!trajectory.ok()) return ToGrpcStatus(trajectory.status());
  for (const auto& node : *trajectory) {
    auto* n = response->add_nodes();
    n->set_stamp_ns(node.stamp_ns);
    *n->mutable_t_world_vehicle() = ToProto(node.T_world_vehicle);
  }
  response->set_source(optimized ? v1::POSE_SOURCE_OPTIMIZED : v1::POSE_SOURCE_EKF);
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::GetMap(grpc::ServerContext* context, const v1::GetMapRequest* request,
                                      v1::GetMapResponse* response) {
  const bool live = request->layer() == v1::MAP_LAYER_LIVE;
  if (Status denied = Allow(context, live ? Action::kGetLiveMap : Action::kGetMap,
                            live ? VehicleTarget(request->vehicle_id()) : MapTarget(MapIdOrDefault(request->map_id())));
      !denied.ok()) {
    return ToGrpcStatus(denied);
  }
  StatusOr<GridRaster> raster = InvalidArgument("layer: unknown value " + std::to_string(request->layer()));
  if (request->layer() == v1::MAP_LAYER_LIVE) {
    if (request->vehicle_id().empty()) return ToGrpcStatus(InvalidArgument("vehicle_id: required for MAP_LAYER_LIVE"));
    if (request->has_region()) {
      return ToGrpcStatus(InvalidArgument("region: not supported for MAP_LAYER_LIVE (the answer is the vehicle's "
                                          "whole live window, engine.live_grid.size_m)"));
    }
    raster = engine_->GetLiveMap(request->vehicle_id());
    if (raster.ok() && request->resolution_m() != 0.0 &&
        std::abs(request->resolution_m() - raster->resolution_m) > 1e-9) {
      return ToGrpcStatus(InvalidArgument("resolution_m: MAP_LAYER_LIVE is served at the live grid's resolution (" +
                                          std::to_string(raster->resolution_m) + " m) only; use 0"));
    }
  } else if (request->layer() == v1::MAP_LAYER_UNSPECIFIED || request->layer() == v1::MAP_LAYER_GLOBAL) {
    std::optional<WorldRegion> region;
    if (request->has_region()) region = FromProto(request->region());
    raster = engine_->GetMap(MapIdOrDefault(request->map_id()), region, request->resolution_m());
  }
  if (!raster.ok()) return ToGrpcStatus(raster.status());
  switch (request->format()) {
    case v1::MAP_FORMAT_UNSPECIFIED:
    case v1::MAP_FORMAT_CELLS:
      *response->mutable_grid() = ToProto(*raster, /*with_cells=*/true);
      break;
    case v1::MAP_FORMAT_PNG: {
      const auto png = EncodePng(*raster);
      if (!png.ok()) return ToGrpcStatus(png.status());
      *response->mutable_grid() = ToProto(*raster, false);
      response->set_image(std::string(png->begin(), png->end()));
      break;
    }
    case v1::MAP_FORMAT_PGM: {
      const auto pgm = EncodePgm(*raster);
      *response->mutable_grid() = ToProto(*raster, false);
      response->set_image(std::string(pgm.begin(), pgm.end()));
      response->set_map_server_yaml(MapServerYaml(*raster, "map.pgm"));
      break;
    }
    default:
      return ToGrpcStatus(InvalidArgument("format: unknown value " + std::to_string(request->format())));
  }
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::GetRoadBoundaries(grpc::ServerContext* context, const v1::GetRoadBoundariesRequest* request,
                                                 v1::GetRoadBoundariesResponse* response) {
  const bool of_vehicle = !request->vehicle_id().empty();
  if (Status denied = Allow(context, of_vehicle ? Action::kGetVehicleBoundaries : Action::kGetMapBoundaries,
                            of_vehicle ? VehicleTarget(request->vehicle_id()) : MapTarget(request->map_id()));
      !denied.ok()) {
    return ToGrpcStatus(denied);
  }
  const bool by_vehicle = !request->vehicle_id().empty(), by_map = !request->map_id().empty();
  if (by_vehicle == by_map) {
    return ToGrpcStatus(InvalidArgument(std::string("vehicle_id, map_id: set exactly one (") +
                                        (by_vehicle ? "both are set" : "neither is set") +
                                        "): vehicle_id for the boundaries around a vehicle, map_id for a map's"));
  }
  if (by_vehicle) {
    if (request->has_region()) {
      return ToGrpcStatus(InvalidArgument("region: only for map_id queries (a vehicle query answers its latest frame)"));
    }
    const auto frame = engine_->GetRoadBoundaries(request->vehicle_id());
    if (!frame.ok()) return ToGrpcStatus(frame.status());
    response->set_stamp_ns(frame->stamp_ns);
    *response->mutable_t_world_vehicle() = ToProto(frame->T_world_vehicle);
    for (const auto& b : frame->boundaries) *response->add_boundaries() = ToProto(b);
    return grpc::Status::OK;
  }
  std::optional<WorldRegion> region;
  if (request->has_region()) {
    const auto& r = request->region();
    if (!std::isfinite(r.min_x_m()) || !std::isfinite(r.min_y_m()) || !std::isfinite(r.max_x_m()) ||
        !std::isfinite(r.max_y_m()) || r.min_x_m() > r.max_x_m() || r.min_y_m() > r.max_y_m()) {
      return ToGrpcStatus(InvalidArgument("region: must be finite with min_x_m <= max_x_m and min_y_m <= max_y_m"));
    }
    region = FromProto(r);
  }
  const auto lines = engine_->GetMapBoundaries(request->map_id(), region);
  if (!lines.ok()) return ToGrpcStatus(lines.status());
  for (const auto& l : *lines) *response->add_boundaries() = ToProto(l);
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::GetDynamicObjects(grpc::ServerContext* context, const v1::GetDynamicObjectsRequest* request,
                                                 v1::GetDynamicObjectsResponse* response) {
  if (Status denied = Allow(context, Action::kGetDynamicObjects, VehicleTarget(request->vehicle_id())); !denied.ok()) return ToGrpcStatus(denied);
  const auto objects = engine_->GetDynamicObjects(request->vehicle_id());
  if (!objects.ok()) return ToGrpcStatus(objects.status());
  for (const auto& o : *objects) *response->add_objects() = ToProto(o);
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::GetMergedView(grpc::ServerContext* context, const v1::GetMergedViewRequest* request,
                                             v1::GetMergedViewResponse* response) {
  if (Status denied = Allow(context, Action::kGetMergedView, VehicleTarget(request->ego_vehicle_id())); !denied.ok()) return ToGrpcStatus(denied);
  if (request->ego_vehicle_id().empty()) return ToGrpcStatus(InvalidArgument("ego_vehicle_id: required"));
  const auto view = engine_->GetMergedView(request->ego_vehicle_id(), request->radius_m());
  if (!view.ok()) return ToGrpcStatus(view.status());
  *response = ToProto(*view);
  const std::size_t bytes = response->ByteSizeLong();
  if (bytes + 1024 > static_cast<std::size_t>(options_.max_message_bytes)) {
    response->Clear();
    return ToGrpcStatus(ResourceExhausted("merged view of \"" + request->ego_vehicle_id() + "\" at radius_m " +
                                          std::to_string(request->radius_m()) + ": " + std::to_string(bytes) +
                                          " bytes, above server.max_message_bytes (" +
                                          std::to_string(options_.max_message_bytes) + "); ask for a smaller radius"));
  }
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::GetStatus(grpc::ServerContext* context, const v1::GetStatusRequest*,
                                         v1::GetStatusResponse* response) {
  if (Status denied = Allow(context, Action::kGetStatus, AccessTarget{}); !denied.ok()) return ToGrpcStatus(denied);
  response->set_serving(!shutting_down_);
  response->set_version(FLEETSLAM_VERSION);
  response->set_uptime_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count());
  response->set_worker_threads(static_cast<uint32_t>(engine_->worker_threads()));
  for (const auto& info : engine_->GetVehicleStatus()) *response->add_vehicles() = ToProto(info);
  for (const auto& info : engine_->GetMapStatus()) *response->add_maps() = ToProto(info);
  auto* durability = response->mutable_durability();
  if (durable_) {
    *durability = durable_->ToStatusProto();
    durability->set_mode("log");
  } else {
    durability->set_mode("none");
    durability->set_healthy(true);
  }
  *durability->mutable_recovery() = recovery_;
  if (guard_) *response->mutable_security() = guard_->ToStatusProto();
  response->mutable_security()->set_open_streams(static_cast<uint64_t>(limits_.open_streams()));
  response->mutable_security()->set_limit_refusals(limits_.refusals());
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::FinishTrajectory(grpc::ServerContext* context, const v1::FinishTrajectoryRequest* request,
                                                v1::FinishTrajectoryResponse* response) {
  if (Status denied = Allow(context, Action::kFinishTrajectory, VehicleTarget(request->vehicle_id())); !denied.ok()) return ToGrpcStatus(denied);
  StatusOr<SessionCounters> counters = Unavailable("not finished");
  uint64_t ticket = 0;
  {
    const auto order = VehicleLogOrder(request->vehicle_id());
    MutexLock lock(order.get());
    counters =
        engine_->FinishTrajectory(request->vehicle_id(), std::chrono::milliseconds(options_.processing_timeout_ms));
    // The trajectory is closed even when its processing outlasted the timeout: that is logged too.
    if (durable_ && (counters.ok() || counters.status().code() == StatusCode::kDeadlineExceeded)) {
      ticket = durable_->LogFinish(request->vehicle_id(), MapOf(request->vehicle_id()));
    }
  }
  if (ticket > 0) {
    if (Status stored = WaitStored(ticket); !stored.ok()) {
      return ToGrpcStatus(stored.WithContext("trajectory finished, but not durable yet"));
    }
  }
  if (!counters.ok()) return ToGrpcStatus(counters.status());
  response->set_last_processed_seq(counters->last_processed_seq);
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::RunFinalOptimization(grpc::ServerContext* context, const v1::RunFinalOptimizationRequest* request,
                                                    v1::RunFinalOptimizationResponse*) {
  if (Status denied = Allow(context, Action::kRunFinalOptimization, MapTarget(MapIdOrDefault(request->map_id()))); !denied.ok()) return ToGrpcStatus(denied);
  const std::string map_id = MapIdOrDefault(request->map_id());
  const Status optimized =
      engine_->RunFinalOptimization(map_id, std::chrono::milliseconds(options_.processing_timeout_ms));
  if (!optimized.ok() || !durable_) return ToGrpcStatus(optimized);
  if (Status stored = WaitStored(durable_->LogFinalOptimization(map_id)); !stored.ok()) {
    return ToGrpcStatus(stored.WithContext("final optimisation done, but not durable yet"));
  }
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::ExportOctoMap(grpc::ServerContext* context, const v1::ExportOctoMapRequest* request,
                                             v1::ExportOctoMapResponse* response) {
  if (Status denied = Allow(context, Action::kExportOctoMap, MapTarget(MapIdOrDefault(request->map_id()))); !denied.ok()) return ToGrpcStatus(denied);
  auto bt = engine_->ExportOctoMap(MapIdOrDefault(request->map_id()));
  if (!bt.ok()) return ToGrpcStatus(bt.status());
  if (bt->size() + 1024 > static_cast<std::size_t>(options_.max_message_bytes)) {
    return ToGrpcStatus(ResourceExhausted("map \"" + MapIdOrDefault(request->map_id()) + "\": the OctoMap file is " +
                                          std::to_string(bt->size()) + " bytes, above server.max_message_bytes (" +
                                          std::to_string(options_.max_message_bytes) + ")"));
  }
  response->set_octomap_bt(std::move(*bt));
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::ExportPoseGraph(grpc::ServerContext* context, const v1::ExportPoseGraphRequest* request,
                                               v1::ExportPoseGraphResponse* response) {
  if (Status denied = Allow(context, Action::kExportPoseGraph, MapTarget(MapIdOrDefault(request->map_id()))); !denied.ok()) return ToGrpcStatus(denied);
  auto g2o = engine_->ExportPoseGraph(MapIdOrDefault(request->map_id()));
  if (!g2o.ok()) return ToGrpcStatus(g2o.status());
  response->set_g2o(std::move(*g2o));
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::SaveState(grpc::ServerContext* context, const v1::SaveStateRequest* request,
                                         v1::SaveStateResponse* response) {
  if (Status denied = Allow(context, Action::kSaveState, AccessTarget{}); !denied.ok()) return ToGrpcStatus(denied);
  const auto path = ResolveStatePath(options_.state_dir, request->path());
  if (!path.ok()) return ToGrpcStatus(path.status());
  auto saved = SaveEngineState(engine_->CaptureState(), *path, FLEETSLAM_VERSION);
  if (!saved.ok()) return ToGrpcStatus(saved.status());
  *response = std::move(*saved);
  return grpc::Status::OK;
}

grpc::Status FleetSlamService::LoadState(grpc::ServerContext* context, const v1::LoadStateRequest* request,
                                         v1::LoadStateResponse* response) {
  if (Status denied = Allow(context, Action::kLoadState, AccessTarget{}); !denied.ok()) return ToGrpcStatus(denied);
  const auto path = ResolveStatePath(options_.state_dir, request->path());
  if (!path.ok()) return ToGrpcStatus(path.status());
  auto state = ReadStateFile(*path);
  if (!state.ok()) return ToGrpcStatus(state.status());
  for (const SavedMap& m : state->maps) response->add_map_ids(m.map_id);
  for (const SavedVehicle& v : state->vehicles) response->add_vehicle_ids(v.vehicle.vehicle_id);
  if (Status restored = engine_->RestoreState(std::move(*state)); !restored.ok()) {
    response->Clear();
    return ToGrpcStatus(restored.WithContext(*path));
  }
  // The loaded maps are settled (restored vehicles are finished): checkpointed now, they survive a crash.
  if (durable_) {
    if (const auto round = durable_->CheckpointSettledMaps(*engine_); !round.ok()) {
      return ToGrpcStatus(round.status().WithContext(
          *path + " is loaded, but not durable yet (the checkpoint is retried every server.checkpoint_interval_s)"));
    }
  }
  return grpc::Status::OK;
}

}  // namespace fleetslam
