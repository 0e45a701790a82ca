#include "client/fleet_client.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <iterator>
#include <grpcpp/support/client_interceptor.h>
#include <mutex>
#include <random>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"

namespace fleetslam {
namespace {

template <typename Response, typename Call>
StatusOr<Response> Unary(Call call) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
  Response response;
  const grpc::Status status = call(&context, &response);
  if (!status.ok()) return FromGrpcStatus(status);
  return response;
}

// Adds `authorization: Bearer <token>` to every call's initial metadata.
class TokenInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit TokenInterceptor(const std::string& token) : value_("Bearer " + token) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->insert({"authorization", value_});
    }
    methods->Proceed();
  }

 private:
  std::string value_;
};

class TokenInterceptorFactory final : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit TokenInterceptorFactory(std::string token) : token_(std::move(token)) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(grpc::experimental::ClientRpcInfo*) override {
    return new TokenInterceptor(token_);
  }

 private:
  std::string token_;
};

StatusOr<std::string> ReadPem(const std::string& option, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) return NotFound(option + " " + path + " cannot be read");
  if (text.empty()) return NotFound(option + " " + path + " cannot be read or is empty");
  return text;
}

StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentials(const ConnectionOptions& o) {
  if (!o.tls()) {
    if (!o.tls_key_file.empty()) return InvalidArgument("--tls-key needs --tls-cert (the client certificate)");
    return grpc::InsecureChannelCredentials();
  }
  if (o.tls_cert_file.empty() != o.tls_key_file.empty()) {
    return InvalidArgument(o.tls_cert_file.empty() ? "--tls-key needs --tls-cert (the client certificate)"
                                                   : "--tls-cert needs --tls-key (the client certificate's key)");
  }
  grpc::SslCredentialsOptions ssl;
  if (!o.tls_ca_file.empty()) {
    FLEETSLAM_ASSIGN_OR_RETURN(ssl.pem_root_certs, ReadPem("--tls-ca", o.tls_ca_file));
  }
  if (!o.tls_cert_file.empty()) {
    FLEETSLAM_ASSIGN_OR_RETURN(ssl.pem_cert_chain, ReadPem("--tls-cert", o.tls_cert_file));
    FLEETSLAM_ASSIGN_OR_RETURN(ssl.pem_private_key, ReadPem("--tls-key", o.tls_key_file));
  }
  return grpc::SslCredentials(ssl);
}

bool Retryable(StatusCode code) { return code == StatusCode::kUnavailable || code == StatusCode::kResourceExhausted; }

}  // namespace

Status FromGrpcStatus(const grpc::Status& status) {
  if (status.ok()) return Status::Ok();
  return Status(static_cast<StatusCode>(status.error_code()), status.error_message());
}

FleetClient::FleetClient(std::shared_ptr<grpc::Channel> channel)
    : channel_(std::move(channel)), stub_(v1::FleetSlam::NewStub(channel_)) {}

StatusOr<std::unique_ptr<FleetClient>> FleetClient::Connect(const std::string& address,
                                                            std::chrono::milliseconds timeout,
                                                            const ConnectionOptions& connection) {
  FLEETSLAM_ASSIGN_OR_RETURN(auto credentials, ChannelCredentials(connection));
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(256 * 1024 * 1024);
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  if (!connection.token.empty()) interceptors.push_back(std::make_unique<TokenInterceptorFactory>(connection.token));
  auto channel =
      grpc::experimental::CreateCustomChannelWithInterceptors(address, credentials, args, std::move(interceptors));
  if (!channel->WaitForConnected(std::chrono::system_clock::now() + timeout)) {
    return Unavailable("cannot connect to fleetslam-server at " + address + " within " +
                       std::to_string(timeout.count()) + " ms" +
                       (connection.tls() ? " (TLS: is the server's certificate signed by --tls-ca and issued for this "
                                           "host? a mutual-TLS server also needs --tls-cert and --tls-key)"
                                         : " (plain text: a TLS server needs --tls-ca)"));
  }
  return std::unique_ptr<FleetClient>(new FleetClient(std::move(channel)));
}

StatusOr<v1::RegisterVehicleResponse> FleetClient::RegisterVehicle(const v1::RegisterVehicleRequest& request) {
  return Unary<v1::RegisterVehicleResponse>(
      [&](grpc::ClientContext* c, v1::RegisterVehicleResponse* r) { return stub_->RegisterVehicle(c, request, r); });
}

StatusOr<v1::ListVehiclesResponse> FleetClient::ListVehicles(const std::string& map_id) {
  v1::ListVehiclesRequest request;
  request.set_map_id(map_id);
  return Unary<v1::ListVehiclesResponse>(
      [&](grpc::ClientContext* c, v1::ListVehiclesResponse* r) { return stub_->ListVehicles(c, request, r); });
}

StatusOr<v1::GetStatusResponse> FleetClient::GetStatus() {
  return Unary<v1::GetStatusResponse>(
      [&](grpc::ClientContext* c, v1::GetStatusResponse* r) { return stub_->GetStatus(c, v1::GetStatusRequest(), r); });
}

StatusOr<v1::GetPoseResponse> FleetClient::GetPose(const std::string& vehicle_id) {
  v1::GetPoseRequest request;
  request.set_vehicle_id(vehicle_id);
  return Unary<v1::GetPoseResponse>(
      [&](grpc::ClientContext* c, v1::GetPoseResponse* r) { return stub_->GetPose(c, request, r); });
}

StatusOr<v1::GetTrajectoryResponse> FleetClient::GetTrajectory(const std::string& vehicle_id) {
  v1::GetTrajectoryRequest request;
  request.set_vehicle_id(vehicle_id);
  return Unary<v1::GetTrajectoryResponse>(
      [&](grpc::ClientContext* c, v1::GetTrajectoryResponse* r) { return stub_->GetTrajectory(c, request, r); });
}

StatusOr<v1::GetDynamicObjectsResponse> FleetClient::GetDynamicObjects(const std::string& vehicle_id) {
  v1::GetDynamicObjectsRequest request;
  request.set_vehicle_id(vehicle_id);
  return Unary<v1::GetDynamicObjectsResponse>(
      [&](grpc::ClientContext* c, v1::GetDynamicObjectsResponse* r) { return stub_->GetDynamicObjects(c, request, r); });
}

StatusOr<v1::GetMapResponse> FleetClient::GetMap(const v1::GetMapRequest& request) {
  return Unary<v1::GetMapResponse>(
      [&](grpc::ClientContext* c, v1::GetMapResponse* r) { return stub_->GetMap(c, request, r); });
}

StatusOr<v1::GetRoadBoundariesResponse> FleetClient::GetRoadBoundaries(const v1::GetRoadBoundariesRequest& request) {
  return Unary<v1::GetRoadBoundariesResponse>(
      [&](grpc::ClientContext* c, v1::GetRoadBoundariesResponse* r) { return stub_->GetRoadBoundaries(c, request, r); });
}

StatusOr<v1::GetMergedViewResponse> FleetClient::GetMergedView(const std::string& ego_vehicle_id, double radius_m) {
  v1::GetMergedViewRequest request;
  request.set_ego_vehicle_id(ego_vehicle_id);
  request.set_radius_m(radius_m);
  return Unary<v1::GetMergedViewResponse>(
      [&](grpc::ClientContext* c, v1::GetMergedViewResponse* r) { return stub_->GetMergedView(c, request, r); });
}

Status FleetClient::Subscribe(const v1::SubscribeRequest& request,
                              const std::function<bool(const v1::Update&)>& on_update,
                              const std::function<void()>& on_live) {
  grpc::ClientContext context;
  auto reader = stub_->Subscribe(&context, request);
  reader->WaitForInitialMetadata();  // the server sends it once the subscription is registered
  if (on_live) on_live();
  v1::Update update;
  while (reader->Read(&update)) {
    if (!on_update(update)) {
      context.TryCancel();
      while (reader->Read(&update)) {
      }
      (void)reader->Finish();
      return Status::Ok();
    }
  }
  return FromGrpcStatus(reader->Finish());
}

StatusOr<v1::ExportOctoMapResponse> FleetClient::ExportOctoMap(const std::string& map_id) {
  v1::ExportOctoMapRequest request;
  request.set_map_id(map_id);
  return Unary<v1::ExportOctoMapResponse>(
      [&](grpc::ClientContext* c, v1::ExportOctoMapResponse* r) { return stub_->ExportOctoMap(c, request, r); });
}

StatusOr<v1::FinishTrajectoryResponse> FleetClient::FinishTrajectory(const std::string& vehicle_id) {
  v1::FinishTrajectoryRequest request;
  request.set_vehicle_id(vehicle_id);
  return Unary<v1::FinishTrajectoryResponse>(
      [&](grpc::ClientContext* c, v1::FinishTrajectoryResponse* r) { return stub_->FinishTrajectory(c, request, r); });
}

StatusOr<v1::RunFinalOptimizationResponse> FleetClient::RunFinalOptimization(const std::string& map_id) {
  v1::RunFinalOptimizationRequest request;
  request.set_map_id(map_id);
  return Unary<v1::RunFinalOptimizationResponse>([&](grpc::ClientContext* c, v1::RunFinalOptimizationResponse* r) {
    return stub_->RunFinalOptimization(c, request, r);
  });
}

StatusOr<v1::ExportPoseGraphResponse> FleetClient::ExportPoseGraph(const std::string& map_id) {
  v1::ExportPoseGraphRequest request;
  request.set_map_id(map_id);
  return Unary<v1::ExportPoseGraphResponse>(
      [&](grpc::ClientContext* c, v1::ExportPoseGraphResponse* r) { return stub_->ExportPoseGraph(c, request, r); });
}

StatusOr<v1::SaveStateResponse> FleetClient::SaveState(const std::string& path) {
  v1::SaveStateRequest request;
  request.set_path(path);
  return Unary<v1::SaveStateResponse>(
      [&](grpc::ClientContext* c, v1::SaveStateResponse* r) { return stub_->SaveState(c, request, r); });
}

StatusOr<v1::LoadStateResponse> FleetClient::LoadState(const std::string& path) {
  v1::LoadStateRequest request;
  request.set_path(path);
  return Unary<v1::LoadStateResponse>(
      [&](grpc::ClientContext* c, v1::LoadStateResponse* r) { return stub_->LoadState(c, request, r); });
}

StatusOr<bool> FleetClient::CheckHealth() {
  auto health = grpc::health::v1::Health::NewStub(channel_);
  const auto r = Unary<grpc::health::v1::HealthCheckResponse>(
      [&](grpc::ClientContext* c, grpc::health::v1::HealthCheckResponse* out) {
        return health->Check(c, grpc::health::v1::HealthCheckRequest(), out);
      });
  if (!r.ok()) return r.status();
  return r->status() == grpc::health::v1::HealthCheckResponse::SERVING;
}

StreamReport FleetClient::StreamVehicle(const std::string& vehicle_id, MessageSource* source,
                                        const StreamOptions& options, StreamProgress* progress) {
  StreamReport report;
  std::mt19937_64 random(std::random_device{}());
  std::chrono::milliseconds step = options.backoff_initial;
  for (int attempt = 1;; ++attempt) {
    const auto done = StreamOnce(vehicle_id, source, options, progress, &report);
    report.status = done.status();  // OK after the final ack
    if (done.ok()) return report;
    bool retry = Retryable(done.status().code());
    // A server that restarted without its store no longer knows the vehicle: register it again.
    if (done.status().code() == StatusCode::kNotFound && options.registration) retry = true;
    if (!retry || attempt >= options.max_attempts) return report;
    ++report.reconnects;
    ++progress->reconnects;
    std::uniform_int_distribution<int64_t> wait_ms(0, step.count());
    std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms(random)));
    step = std::min(options.backoff_max, step * 2);
    if (options.registration) {
      const auto registered = RegisterVehicle(*options.registration);
      if (!registered.ok() && !Retryable(registered.status().code())) {
        report.status = registered.status().WithContext("registering again");
        return report;
      }
    }
  }
}

// One Ingest stream: returns true when the final ack arrived, or the status that ended the stream.
StatusOr<bool> FleetClient::StreamOnce(const std::string& vehicle_id, MessageSource* source,
                                       const StreamOptions& options, StreamProgress* progress, StreamReport* report) {
  grpc::ClientContext context;
  auto stream = stub_->Ingest(&context);
  v1::IngestRequest open;
  open.mutable_open()->set_vehicle_id(vehicle_id);
  if (!stream->Write(open)) return FromGrpcStatus(stream->Finish());
  v1::IngestResponse first;
  if (!stream->Read(&first)) return FromGrpcStatus(stream->Finish());
  const uint64_t resume_after = first.ack().last_accepted_seq();
  report->last_accepted_seq = first.ack().last_accepted_seq();
  report->last_processed_seq = first.ack().last_processed_seq();
  report->last_stored_seq = first.ack().last_stored_seq();
  report->durable = first.ack().durable();

  std::mutex mutex;
  std::condition_variable cv;
  uint64_t acked_seq = resume_after;  // highest seq the server has answered for (accepted or rejected)
  bool final_seen = false, reader_done = false;
  // Written but not yet answered: seq and when it was written (for StreamReport::ack_latency_ms).
  std::deque<std::pair<uint64_t, std::chrono::steady_clock::time_point>> unanswered;
  std::thread reader([&] {
    v1::IngestResponse response;
    while (stream->Read(&response)) {
      const auto& ack = response.ack();
      std::lock_guard<std::mutex> lock(mutex);
      acked_seq = std::max(acked_seq, ack.last_accepted_seq());
      for (const auto& r : ack.rejections()) {
        acked_seq = std::max(acked_seq, r.seq());
        report->rejections.push_back(r);
        ++progress->rejected;
      }
      const auto now = std::chrono::steady_clock::now();
      while (!unanswered.empty() && unanswered.front().first <= acked_seq) {
        report->ack_latency_ms.push_back(
            std::chrono::duration<float, std::milli>(now - unanswered.front().second).count());
        unanswered.pop_front();
      }
      report->duplicates += ack.duplicates();
      progress->duplicates += ack.duplicates();
      report->last_accepted_seq = ack.last_accepted_seq();
      report->last_processed_seq = ack.last_processed_seq();
      report->last_stored_seq = ack.last_stored_seq();
      report->durable = ack.durable();
      progress->acknowledged_seq = ack.durable() ? ack.last_stored_seq() : ack.last_accepted_seq();
      progress->processed_seq = ack.last_processed_seq();
      if (ack.final()) final_seen = true;
      cv.notify_all();
    }
    std::lock_guard<std::mutex> lock(mutex);
    reader_done = true;
    cv.notify_all();
  });

  Status source_status = source->Restart();
  const auto wall_start = std::chrono::steady_clock::now();
  int64_t first_stamp_ns = -1;
  v1::IngestRequest request;
  bool write_failed = false;
  while (source_status.ok() && source->Next(request.mutable_message())) {
    const auto& m = request.message();
    if (m.seq() <= resume_after) {
      ++report->skipped_already_accepted;
      continue;
    }
    if (options.rate > 0.0) {
      if (first_stamp_ns < 0) first_stamp_ns = m.stamp_ns();
      const auto due = wall_start + std::chrono::nanoseconds(
                                        static_cast<int64_t>(static_cast<double>(m.stamp_ns() - first_stamp_ns) / options.rate));
      std::this_thread::sleep_until(due);
    }
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait(lock, [&] { return reader_done || m.seq() <= acked_seq + options.max_in_flight; });
      if (reader_done) break;
      unanswered.emplace_back(m.seq(), std::chrono::steady_clock::now());
    }
    if (!stream->Write(request)) {
      write_failed = true;
      break;
    }
    ++report->sent;
    ++progress->sent;
  }
  if (source_status.ok()) source_status = source->status();
  if (!write_failed) stream->WritesDone();
  reader.join();
  const Status finish = FromGrpcStatus(stream->Finish());
  if (!source_status.ok()) return source_status;
  if (!finish.ok()) return finish;
  if (!final_seen) return Unavailable("the Ingest stream ended without its final acknowledgement");
  return true;
}

}  // namespace fleetslam
