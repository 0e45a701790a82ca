// FleetSlamService::Ingest: one vehicle's bidirectional sensor stream (protocol in service.proto), as a gRPC
// callback reactor: an open stream holds no thread.
//
// The stream is read as raw frames (grpc::ByteBuffer) and each is parsed here: gRPC's typed read answers
// false for a frame that does not parse, exactly as for a client that half-closed, and the stream would end OK
// with no answer. A frame that is not an IngestRequest ends the stream with INVALID_ARGUMENT saying so.
//
// One step at a time: a frame is read, taken in, and the next read starts only after the step's write (an ack
// every server.ack_every messages or when a message arrives server.ack_interval_ms after the oldest one not yet
// acknowledged, a rejection) is done, so a client is slowed exactly as before: by acks it
// waits for, and by its vehicle's full queue. What a step waits for (queue space, the commit of the stream's
// latest message, the vehicle's processing at the end) is checked by the service's StreamWaiter without
// blocking a gRPC thread; the deadlines are those of the blocking calls before (engine.enqueue_timeout_ms,
// server.commit_wait_ms, server.processing_timeout_ms).
#include <grpcpp/support/proto_buffer_reader.h>
#include <grpcpp/impl/codegen/proto_utils.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>

#include "api/translate.h"
#include "server/fleetslam_service.h"
#include "server/grpc_status.h"

namespace fleetslam {

class IngestReactor final : public grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer> {
 public:
  IngestReactor(FleetSlamService* service, grpc::CallbackServerContext* context)
      : service_(service), context_(context) {
    if (service_->shutting_down_) {
      End(ToGrpcStatus(Unavailable("the server is shutting down")));
      return;
    }
    // Who is streaming is known before anything is read; what they may stream, once `open` names the vehicle.
    if (service_->guard_) {
      auto authenticated = service_->guard_->Authenticate(*context_);
      if (!authenticated.ok()) {
        End(ToGrpcStatus(authenticated.status()));
        return;
      }
      principal_ = std::move(*authenticated);
    }
    StartRead(&in_);
  }

  ~IngestReactor() override { ReleaseStream(); }

  void OnReadDone(bool ok) override {
    if (!ok) {
      if (!stream_open_) {
        End(grpc::Status::OK);  // the client closed without sending anything
      } else {
        HalfClosed();
      }
      return;
    }
    ++frames_;
    request_.Clear();
    grpc::ProtoBufferReader reader(&in_);
    if (!request_.ParseFromZeroCopyStream(&reader)) {
      if (!stream_open_) {
        End(Unparsable());
        return;
      }
      spdlog::warn("ingest: vehicle {} stream ended: frame {} is not an IngestRequest", vehicle_id_, frames_);
      SendPendingThen([this] { End(Unparsable()); }, /*end_if_write_fails=*/false);
      return;
    }
    if (!stream_open_) {
      Open();
    } else {
      TakeMessage();
    }
  }

  void OnWriteDone(bool ok) override {
    std::function<void()> next = std::move(after_write_);
    after_write_ = nullptr;
    if (!ok && end_if_write_fails_) {
      End(grpc::Status::OK);  // the client is gone
      return;
    }
    next();
  }

  void OnCancel() override { cancelled_ = true; }

  void OnDone() override { delete this; }

 private:
  using Kind = AcceptOutcome::Kind;

  grpc::Status Unparsable() const {
    return ToGrpcStatus(InvalidArgument("frame " + std::to_string(frames_) +
                                        " of the stream could not be parsed as a fleetslam.v1.IngestRequest; the "
                                        "stream ends (the frames before it were taken)"));
  }

  // The status goes to the client only after the vehicle's stream slot and the caller's stream budget are given
  // back: a client that reconnects at once finds its vehicle free.
  void End(const grpc::Status& status) {
    if (finished_) return;
    finished_ = true;
    ReleaseStream();
    Finish(status);
  }

  void ReleaseStream() {
    if (stream_open_) {
      stream_open_ = false;
      service_->engine_->CloseStream(vehicle_id_);
      service_->metrics_->StreamClosed();
    }
    budget_.reset();
  }

  // The first frame: `open`, naming the vehicle.
  void Open() {
    if (!request_.has_open()) {
      End(ToGrpcStatus(InvalidArgument("the first IngestRequest must be `open` naming the vehicle")));
      return;
    }
    vehicle_id_ = request_.open().vehicle_id();
    if (principal_) {
      if (Status denied = service_->guard_->Authorize(*context_, *principal_, Action::kIngest,
                                                      service_->VehicleTarget(vehicle_id_));
          !denied.ok()) {
        End(ToGrpcStatus(denied));
        return;
      }
    }
    // The caller's budget (server.limits): its streams, then each message. Without access control every caller
    // is the operator "anonymous".
    caller_ = principal_ ? principal_->name : std::string("anonymous");
    auto budget = service_->limits_.OpenStream(caller_);
    if (!budget.ok()) {
      spdlog::warn("ingest: stream of {} for vehicle {} refused: {}", caller_, vehicle_id_,
                   budget.status().ToString());
      End(ToGrpcStatus(budget.status()));
      return;
    }
    budget_.emplace(std::move(*budget));
    if (const auto opened = service_->engine_->OpenStream(vehicle_id_); !opened.ok()) {
      End(ToGrpcStatus(opened.status()));
      return;
    }
    stream_open_ = true;
    service_->metrics_->StreamOpened();
    spdlog::info("ingest: stream opened for vehicle {} from {}", vehicle_id_, context_->peer());
    map_id_ = service_->durable_ ? service_->MapOf(vehicle_id_) : std::string();
    log_order_ = service_->VehicleLogOrder(vehicle_id_);
    SendPendingThen([this] { StartRead(&in_); });
  }

  // A `message` frame: admitted, translated and offered to the engine.
  void TakeMessage() {
    if (!request_.has_message()) {
      End(ToGrpcStatus(InvalidArgument(request_.has_open() ? "`open` may only be the first request of a stream"
                                                           : "IngestRequest: neither `open` nor `message` is set")));
      return;
    }
    unacked_read_ = std::chrono::steady_clock::now();
    if (Status admitted = service_->limits_.AdmitMessage(caller_, *unacked_read_); !admitted.ok()) {
      // Nothing of this message is taken; the client resumes after the last acknowledged seq.
      EndAfterPending(admitted, "");
      return;
    }
    if (service_->durable_) {
      // Nothing is taken in that cannot be made durable (RESOURCE_EXHAUSTED for a full store, UNAVAILABLE...).
      if (Status h = service_->durable_->health(); !h.ok()) {
        EndAfterPending(h, "the durable store takes no data");
        return;
      }
    }
    const AcceptOutcome outcome = Offer();
    if (outcome.kind != Kind::kQueueFull) {
      Taken(outcome);
      return;
    }
    // The vehicle's queue is full: offered again as space frees, for engine.enqueue_timeout_ms.
    const int timeout_ms = service_->engine_->options().enqueue_timeout_ms;
    auto retried = std::make_shared<AcceptOutcome>(outcome);
    service_->waiter_.Add(
        [this, retried] {
          *retried = Offer();
          return retried->kind != Kind::kQueueFull;
        },
        std::chrono::milliseconds(1), std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms),
        [this, retried, timeout_ms](bool ready) {
          if (ready) {
            Taken(*retried);
            return;
          }
          Taken({Kind::kStreamError,
                 ResourceExhausted(retried->status.message() + " for " + std::to_string(timeout_ms) +
                                   " ms; resume from the last acknowledged seq")});
        });
  }

  // The engine's answer to the current message, logged when accepted.
  AcceptOutcome Offer() {
    auto message = FromProto(request_.message());
    if (!message.ok()) {
      service_->engine_->CountRejected(vehicle_id_);
      return {Kind::kRejected, message.status()};
    }
    MutexLock lock(log_order_.get());
    AcceptOutcome outcome = service_->engine_->Accept(vehicle_id_, std::move(*message), Backpressure::kNone);
    if (service_->durable_ && outcome.kind == Kind::kAccepted) {
      last_ticket_ = service_->durable_->LogMessage(vehicle_id_, map_id_, request_.message());
    }
    return outcome;
  }

  void Taken(const AcceptOutcome& outcome) {
    ServerMetrics& metrics = *service_->metrics_;
    switch (outcome.kind) {
      case Kind::kAccepted:
        metrics.CountAccepted();
        ++since_ack_;
        break;
      case Kind::kDuplicate:
        metrics.CountDuplicate();
        pending_.set_duplicates(pending_.duplicates() + 1);
        ++since_ack_;
        break;
      case Kind::kRejected: {
        metrics.CountRejected(outcome.status.code());
        auto* r = pending_.add_rejections();
        r->set_seq(request_.message().seq());
        r->set_code(static_cast<int>(outcome.status.code()));
        r->set_message(outcome.status.message());
        spdlog::debug("ingest: vehicle {} seq {} rejected: {}", vehicle_id_, request_.message().seq(),
                      outcome.status.ToString());
        SendPendingThen([this] { StartRead(&in_); });
        return;
      }
      case Kind::kStreamError:
      case Kind::kQueueFull:
        EndAfterPending(outcome.status, "");
        return;
    }
    if (since_ack_ == 1) oldest_unacked_ = *unacked_read_;
    const int interval_ms = service_->options_.ack_interval_ms;
    const bool due = since_ack_ >= service_->options_.ack_every ||
                     (interval_ms > 0 && *unacked_read_ - oldest_unacked_ >= std::chrono::milliseconds(interval_ms));
    if (!due) {
      StartRead(&in_);
      return;
    }
    // An ack reports what is durable: it waits (server.commit_wait_ms) for the stream's latest commit (the other
    // streams' messages go into the same commit meanwhile). A store that fails ends the stream with its
    // reason; a slow one only makes the ack report less.
    WhenStored(std::chrono::milliseconds(service_->options_.commit_wait_ms), [this](const Status& stored) {
      const Status failed = stored.code() == StatusCode::kDeadlineExceeded ? Status::Ok() : stored;
      SendPendingThen([this, failed] {
        if (failed.ok()) {
          StartRead(&in_);
        } else {
          End(ToGrpcStatus(failed));
        }
      });
    });
  }

  // The client half-closed: the final ack once everything accepted is durable and processed.
  void HalfClosed() {
    if (cancelled_) {
      End(grpc::Status::CANCELLED);
      return;
    }
    const auto timeout = std::chrono::milliseconds(service_->options_.processing_timeout_ms);
    WhenStored(timeout, [this, timeout](const Status& stored) {
      if (!stored.ok()) {
        SendPendingThen([this, stored] { End(ToGrpcStatus(stored)); }, false);
        return;
      }
      EngineInterface* engine = service_->engine_;
      service_->waiter_.Add([this, engine] { return engine->WaitProcessed(vehicle_id_, std::chrono::milliseconds(0)).ok(); },
                            std::chrono::milliseconds(2), std::chrono::steady_clock::now() + timeout,
                            [this, engine, timeout](bool) {
                              const auto processed = engine->WaitProcessed(vehicle_id_, std::chrono::milliseconds(0));
                              if (!processed.ok()) {
                                const Status late = processed.status().code() == StatusCode::kDeadlineExceeded
                                                        ? Status(StatusCode::kDeadlineExceeded, "vehicle \"" + vehicle_id_ +
                                                                           "\": processing did not finish within " +
                                                                           std::to_string(timeout.count()) + " ms")
                                                        : processed.status();
                                End(ToGrpcStatus(late));
                                return;
                              }
                              pending_.set_final(true);
                              spdlog::info("ingest: stream closed for vehicle {} (last processed seq {})", vehicle_id_,
                                           processed->last_processed_seq);
                              SendPendingThen([this] { End(grpc::Status::OK); }, false);
                            });
    });
  }

  // Runs `then` with the commit's outcome of the stream's latest logged message: OK at once without a durable
  // store or anything logged, else once it is durable, the store's failure, or DEADLINE_EXCEEDED after `timeout`.
  void WhenStored(std::chrono::milliseconds timeout, std::function<void(const Status&)> then) {
    DurableIngest* durable = service_->durable_;
    const uint64_t ticket = last_ticket_;
    if (!durable || ticket == 0) {
      then(Status::Ok());
      return;
    }
    const auto check = [durable, ticket] { return durable->WaitDurable(ticket, std::chrono::milliseconds(0)); };
    if (Status now = check(); now.code() != StatusCode::kDeadlineExceeded) {
      then(now);
      return;
    }
    service_->waiter_.Add([check] { return check().code() != StatusCode::kDeadlineExceeded; },
                          std::chrono::milliseconds(1), std::chrono::steady_clock::now() + timeout,
                          [durable, ticket, timeout, then = std::move(then)](bool ready) {
                            then(ready ? durable->WaitDurable(ticket, std::chrono::milliseconds(0))
                                       : Status(StatusCode::kDeadlineExceeded, "commit of the stream's latest message not durable after " +
                                                          std::to_string(timeout.count()) + " ms"));
                          });
  }

  // Sends what is pending (duplicates, rejections, the counters and the durable seq), then the stream ends with
  // `status` (with `context` added).
  void EndAfterPending(const Status& status, const std::string& context) {
    service_->metrics_->CountRejected(status.code());
    spdlog::warn("ingest: vehicle {} stream ended: {}", vehicle_id_, status.ToString());
    const Status ended = context.empty() ? status : status.WithContext(context);
    SendPendingThen([this, ended] { End(ToGrpcStatus(ended)); }, false);
  }

  // Writes the pending ack, then runs `next`. When the write fails (the client is gone) the stream ends OK,
  // unless `end_if_write_fails` is false (`next` ends it anyway).
  void SendPendingThen(std::function<void()> next, bool end_if_write_fails = true) {
    v1::IngestResponse response;
    *response.mutable_ack() = pending_;
    service_->FillAck(vehicle_id_, response.mutable_ack());
    if (unacked_read_) {
      service_->metrics_->ObserveAckLatency(std::chrono::steady_clock::now() - *unacked_read_, pending_.final());
      unacked_read_.reset();
    }
    pending_.Clear();
    since_ack_ = 0;
    out_.Clear();
    bool own_buffer = false;
    if (const grpc::Status serialized =
            grpc::SerializationTraits<v1::IngestResponse>::Serialize(response, &out_, &own_buffer);
        !serialized.ok()) {
      End(serialized);
      return;
    }
    after_write_ = std::move(next);
    end_if_write_fails_ = end_if_write_fails;
    StartWrite(&out_);
  }

  FleetSlamService* const service_;
  grpc::CallbackServerContext* const context_;
  std::optional<Principal> principal_;
  std::string caller_;
  std::optional<PrincipalLimits::StreamSlot> budget_;
  std::string vehicle_id_;
  std::string map_id_;
  std::shared_ptr<Mutex> log_order_;
  bool stream_open_ = false;  // the engine's stream slot is held (given back when the stream ends)
  bool finished_ = false;
  std::atomic<bool> cancelled_{false};

  grpc::ByteBuffer in_;
  grpc::ByteBuffer out_;
  v1::IngestRequest request_;
  uint64_t frames_ = 0;
  v1::IngestAck pending_;
  int since_ack_ = 0;
  uint64_t last_ticket_ = 0;  // the latest message logged on this stream
  // When the frame of the latest message not yet covered by an ack was read (the ack latency's start).
  std::optional<std::chrono::steady_clock::time_point> unacked_read_;
  // ... and of the oldest (server.ack_interval_ms).
  std::chrono::steady_clock::time_point oldest_unacked_;
  std::function<void()> after_write_;
  bool end_if_write_fails_ = true;
};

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

grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* FleetSlamService::Ingest(
    grpc::CallbackServerContext* context) {
  return new IngestReactor(this, context);
}

}  // namespace fleetslam
