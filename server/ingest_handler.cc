// FleetSlamService::IngestFrames: one vehicle's bidirectional sensor stream (protocol in service.proto).
//
// The stream is read as raw frames (grpc::ByteBuffer) and each is parsed here: gRPC's typed Read() answers
// false for a frame that does not parse, exactly as for a client that half-closed, and the stream would end OK
// with no answer. A frame that is not an IngestRequest ends the stream with INVALID_ARGUMENT saying so.
#include <grpcpp/support/proto_buffer_reader.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>

#include "api/translate.h"
#include "server/fleetslam_service.h"
#include "server/grpc_status.h"

namespace fleetslam {
namespace {

using Stream = FleetSlamService::IngestFrameStream;

enum class Frame { kRequest, kEnd, kUnparsable };

// The next request of the stream: kEnd when the client half-closed (or the call ended), kUnparsable when the
// frame is not an IngestRequest.
Frame ReadRequest(Stream* stream, v1::IngestRequest* request) {
  grpc::ByteBuffer buffer;
  if (!stream->Read(&buffer)) return Frame::kEnd;
  request->Clear();
  grpc::ProtoBufferReader reader(&buffer);
  if (!request->ParseFromZeroCopyStream(&reader)) return Frame::kUnparsable;
  return Frame::kRequest;
}

grpc::Status Unparsable(uint64_t frame) {
  return ToGrpcStatus(InvalidArgument("frame " + std::to_string(frame) +
                                      " of the stream could not be parsed as a fleetslam.v1.IngestRequest; the "
                                      "stream ends (the frames before it were taken)"));
}

// Closes the vehicle's stream slot however the handler returns (and counts the stream while it is open).
class StreamSlot {
 public:
  StreamSlot(EngineInterface* engine, ServerMetrics* metrics, std::string vehicle_id)
      : engine_(engine), metrics_(metrics), vehicle_id_(std::move(vehicle_id)) {
    metrics_->StreamOpened();
  }
  ~StreamSlot() {
    engine_->CloseStream(vehicle_id_);
    metrics_->StreamClosed();
  }
  StreamSlot(const StreamSlot&) = delete;
  StreamSlot& operator=(const StreamSlot&) = delete;

 private:
  EngineInterface* engine_;
  ServerMetrics* metrics_;
  std::string vehicle_id_;
};

}  // namespace

void FleetSlamService::FillAck(const std::string& vehicle_id, v1::IngestAck* ack) const {
  if (const auto counters = engine_->GetCounters(vehicle_id); counters.ok()) {
    ack->set_last_accepted_seq(counters->last_accepted_seq);
    ack->set_last_processed_seq(counters->last_processed_seq);
  }
  if (durable_) {
    ack->set_durable(true);
    ack->set_last_stored_seq(durable_->stored_seq(vehicle_id));
  }
}

grpc::Status FleetSlamService::IngestFrames(grpc::ServerContext* context, Stream* stream) {
  if (shutting_down_) return ToGrpcStatus(Unavailable("the server is shutting down"));
  // Who is streaming is known before anything is read; what they may stream, once `open` names the vehicle.
  std::optional<Principal> principal;
  if (guard_) {
    auto authenticated = guard_->Authenticate(*context);
    if (!authenticated.ok()) return ToGrpcStatus(authenticated.status());
    principal = std::move(*authenticated);
  }
  v1::IngestRequest request;
  uint64_t frames = 1;
  switch (ReadRequest(stream, &request)) {
    case Frame::kEnd:
      return grpc::Status::OK;  // client closed without sending anything
    case Frame::kUnparsable:
      return Unparsable(frames);
    case Frame::kRequest:
      break;
  }
  if (!request.has_open()) {
    return ToGrpcStatus(InvalidArgument("the first IngestRequest must be `open` naming the vehicle"));
  }
  const std::string vehicle_id = request.open().vehicle_id();
  if (principal) {
    if (Status denied = guard_->Authorize(*context, *principal, Action::kIngest, VehicleTarget(vehicle_id));
        !denied.ok()) {
      return ToGrpcStatus(denied);
    }
  }
  // The caller's budget (server.limits): its streams, then each message. Without access control every caller
  // is the operator "anonymous".
  const std::string caller = principal ? principal->name : std::string("anonymous");
  auto budget = limits_.OpenStream(caller);
  if (!budget.ok()) {
    spdlog::warn("ingest: stream of {} for vehicle {} refused: {}", caller, vehicle_id, budget.status().ToString());
    return ToGrpcStatus(budget.status());
  }
  if (const auto opened = engine_->OpenStream(vehicle_id); !opened.ok()) return ToGrpcStatus(opened.status());
  StreamSlot slot(engine_, metrics_.get(), vehicle_id);
  spdlog::info("ingest: stream opened for vehicle {} from {}", vehicle_id, context->peer());

  v1::IngestResponse response;
  FillAck(vehicle_id, response.mutable_ack());
  if (!stream->Write(response)) return grpc::Status::OK;

  const std::string map_id = durable_ ? MapOf(vehicle_id) : std::string();
  const std::shared_ptr<Mutex> log_order = VehicleLogOrder(vehicle_id);
  v1::IngestAck pending;
  int since_ack = 0;
  uint64_t last_ticket = 0;  // the latest message logged on this stream
  // When the frame of the latest message not yet covered by an ack was read (the ack latency's start).
  std::optional<std::chrono::steady_clock::time_point> unacked_read;
  const auto send_pending = [&]() -> bool {
    v1::IngestResponse r;
    *r.mutable_ack() = pending;
    FillAck(vehicle_id, r.mutable_ack());
    if (unacked_read) {
      metrics_->ObserveAckLatency(std::chrono::steady_clock::now() - *unacked_read, pending.final());
      unacked_read.reset();
    }
    pending.Clear();
    since_ack = 0;
    return stream->Write(r);
  };
  // An ack reports what is durable: it waits for the stream's latest commit (the other streams' messages go
  // into the same commit meanwhile). A store that fails ends the stream with its reason; a slow one only
  // makes the ack report less.
  const auto wait_stored = [&]() -> Status {
    const Status stored = WaitStored(last_ticket);
    return stored.code() == StatusCode::kDeadlineExceeded ? Status::Ok() : stored;
  };

  Frame frame;
  while ((frame = ReadRequest(stream, &request)) == Frame::kRequest) {
    ++frames;
    if (!request.has_message()) {
      return ToGrpcStatus(InvalidArgument(request.has_open() ? "`open` may only be the first request of a stream"
                                                              : "IngestRequest: neither `open` nor `message` is set"));
    }
    unacked_read = std::chrono::steady_clock::now();
    if (Status admitted = limits_.AdmitMessage(caller, *unacked_read); !admitted.ok()) {
      // Nothing of this message is taken; the client resumes after the last acknowledged seq.
      metrics_->CountRejected(admitted.code());
      send_pending();
      spdlog::warn("ingest: vehicle {} stream ended: {}", vehicle_id, admitted.ToString());
      return ToGrpcStatus(admitted);
    }
    if (durable_) {
      // Nothing is taken in that cannot be made durable (RESOURCE_EXHAUSTED for a full store, UNAVAILABLE...).
      if (Status h = durable_->health(); !h.ok()) {
        metrics_->CountRejected(h.code());
        send_pending();
        spdlog::warn("ingest: vehicle {} refused: {}", vehicle_id, h.ToString());
        return ToGrpcStatus(h.WithContext("the durable store takes no data"));
      }
    }
    const uint64_t seq = request.message().seq();
    auto message = FromProto(request.message());
    AcceptOutcome outcome;
    if (!message.ok()) {
      engine_->CountRejected(vehicle_id);
      outcome = {AcceptOutcome::Kind::kRejected, message.status()};
    } else {
      MutexLock lock(log_order.get());
      outcome = engine_->Accept(vehicle_id, std::move(*message));
      if (durable_ && outcome.kind == AcceptOutcome::Kind::kAccepted) {
        last_ticket = durable_->LogMessage(vehicle_id, map_id, request.message());
      }
    }
    switch (outcome.kind) {
      case AcceptOutcome::Kind::kAccepted:
        metrics_->CountAccepted();
        ++since_ack;
        break;
      case AcceptOutcome::Kind::kDuplicate:
        metrics_->CountDuplicate();
        pending.set_duplicates(pending.duplicates() + 1);
        ++since_ack;
        break;
      case AcceptOutcome::Kind::kRejected: {
        metrics_->CountRejected(outcome.status.code());
        auto* r = pending.add_rejections();
        r->set_seq(seq);
        r->set_code(static_cast<int>(outcome.status.code()));
        r->set_message(outcome.status.message());
        spdlog::debug("ingest: vehicle {} seq {} rejected: {}", vehicle_id, seq, outcome.status.ToString());
        if (!send_pending()) return grpc::Status::OK;
        break;
      }
      case AcceptOutcome::Kind::kStreamError:
        metrics_->CountRejected(outcome.status.code());
        send_pending();
        spdlog::warn("ingest: vehicle {} stream ended: {}", vehicle_id, outcome.status.ToString());
        return ToGrpcStatus(outcome.status);
    }
    if (since_ack >= options_.ack_every) {
      const Status stored = wait_stored();
      if (!send_pending()) return grpc::Status::OK;
      if (!stored.ok()) return ToGrpcStatus(stored);
    }
  }
  if (frame == Frame::kUnparsable) {
    send_pending();
    spdlog::warn("ingest: vehicle {} stream ended: frame {} is not an IngestRequest", vehicle_id, frames + 1);
    return Unparsable(frames + 1);
  }
  if (context->IsCancelled()) return grpc::Status::CANCELLED;

  // The client half-closed: report once everything accepted is durable and processed.
  if (durable_ && last_ticket > 0) {
    const Status stored =
        durable_->WaitDurable(last_ticket, std::chrono::milliseconds(options_.processing_timeout_ms));
    if (!stored.ok()) {
      send_pending();
      return ToGrpcStatus(stored);
    }
  }
  const auto processed = engine_->WaitProcessed(vehicle_id, std::chrono::milliseconds(options_.processing_timeout_ms));
  if (!processed.ok()) return ToGrpcStatus(processed.status());
  pending.set_final(true);
  send_pending();
  spdlog::info("ingest: stream closed for vehicle {} (last processed seq {})", vehicle_id, processed->last_processed_seq);
  return grpc::Status::OK;
}

}  // namespace fleetslam
