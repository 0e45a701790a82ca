// FleetSlamService::Subscribe: pushes pose, map and warning updates until the client cancels or the server stops,
// as a gRPC callback reactor: an open subscription holds no thread. The engine's workers deliver events to the
// reactor (an EngineListener), which queues them and writes one at a time.
#include <atomic>
#include <deque>
#include <set>

#include "api/translate.h"
#include "core/common/mutex.h"
#include "server/fleetslam_service.h"
#include "server/grpc_status.h"

namespace fleetslam {

class SubscribeReactor final : public grpc::ServerWriteReactor<v1::Update>, public EngineListener {
 public:
  SubscribeReactor(FleetSlamService* service, grpc::CallbackServerContext* context, const v1::SubscribeRequest& request)
      : service_(service),
        vehicles_(request.vehicle_ids().begin(), request.vehicle_ids().end()),
        capacity_(static_cast<std::size_t>(service->options_.subscriber_queue)) {
    for (int k : request.kinds()) {
      if (k != v1::UPDATE_KIND_POSE && k != v1::UPDATE_KIND_MAP && k != v1::UPDATE_KIND_WARNINGS) {
        End(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "kinds: unknown update kind " + std::to_string(k)));
        return;
      }
      kinds_.insert(k);
    }
    if (Status denied = service_->Allow(context, Action::kSubscribe, AccessTarget{}); !denied.ok()) {
      End(ToGrpcStatus(denied));
      return;
    }
    {
      MutexLock lock(&service_->subscribers_mu_);
      service_->subscribers_.insert(this);
    }
    if (service_->shutting_down_) {
      End(ToGrpcStatus(Unavailable("the server is shutting down")));
      return;
    }
    service_->engine_->AddListener(this);
    listening_ = true;
    // Initial metadata tells the client the subscription is live: every update after it is delivered.
    StartSendInitialMetadata();
  }

  void OnSendInitialMetadataDone(bool ok) override {
    if (!ok) {
      End(grpc::Status::OK);
      return;
    }
    {
      MutexLock lock(&mu_);
      live_ = true;
    }
    WriteNext();
  }

  void OnWriteDone(bool ok) override {
    {
      MutexLock lock(&mu_);
      writing_ = false;
    }
    if (!ok) {
      End(grpc::Status::OK);  // the client is gone
      return;
    }
    WriteNext();
  }

  void OnCancel() override { End(grpc::Status::OK); }

  void OnDone() override {
    if (listening_) service_->engine_->RemoveListener(this);  // returns once no event is being delivered to it
    {
      MutexLock lock(&service_->subscribers_mu_);
      service_->subscribers_.erase(this);
    }
    Release();
  }

  // EndSubscriptions holds a reference while it ends the stream, so the reactor outlives that call.
  void Hold() { ++refs_; }
  void Release() {
    if (--refs_ == 0) delete this;
  }

  // Finishes the stream once (from the constructor, a failed write, a cancel or the server's shutdown).
  void End(const grpc::Status& status) FLEETSLAM_EXCLUDES(mu_) {
    {
      MutexLock lock(&mu_);
      if (finished_) return;
      finished_ = true;
    }
    Finish(status);
  }

  void OnPose(const PoseEvent& e) override {
    if (!Wants(v1::UPDATE_KIND_POSE) || (!vehicles_.empty() && vehicles_.count(e.vehicle_id) == 0)) return;
    v1::Update u;
    auto* p = u.mutable_pose();
    p->set_vehicle_id(e.vehicle_id);
    p->set_stamp_ns(e.pose.stamp_ns);
    *p->mutable_t_world_vehicle() = ToProto(e.pose.T_world_vehicle);
    p->set_last_processed_seq(e.last_processed_seq);
    Push(std::move(u));
  }

  void OnMap(const MapEvent& e) override {
    if (!Wants(v1::UPDATE_KIND_MAP)) return;
    v1::Update u;
    auto* m = u.mutable_map();
    m->set_map_id(e.map_id);
    *m->mutable_changed_region() = ToProto(e.changed_region);
    m->set_map_version(e.map_version);
    Push(std::move(u));
  }

  bool WantsWarnings() const override { return Wants(v1::UPDATE_KIND_WARNINGS); }

  // Only changes are delivered: a warning that arose, changed level or cleared.
  void OnWarnings(const WarningEvent& e) override {
    if (!e.changed || (!vehicles_.empty() && vehicles_.count(e.ego_vehicle_id) == 0)) return;
    v1::Update u;
    *u.mutable_warnings() = ToWarningUpdate(e);
    Push(std::move(u));
  }

 private:
  ~SubscribeReactor() override = default;

  bool Wants(int kind) const { return kinds_.empty() || kinds_.count(kind) > 0; }

  // Queues an update (when full, the oldest is dropped and counted) and writes it if no write is in flight.
  void Push(v1::Update u) FLEETSLAM_EXCLUDES(mu_) {
    {
      MutexLock lock(&mu_);
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(std::move(u));
    }
    WriteNext();
  }

  void WriteNext() FLEETSLAM_EXCLUDES(mu_) {
    {
      MutexLock lock(&mu_);
      if (!live_ || writing_ || finished_ || queue_.empty()) return;
      current_ = std::move(queue_.front());
      queue_.pop_front();
      current_.set_dropped_before(dropped_);
      dropped_ = 0;
      writing_ = true;
    }
    StartWrite(&current_);  // `current_` is not touched again until OnWriteDone
  }

  FleetSlamService* const service_;
  const std::set<std::string> vehicles_;
  std::set<int> kinds_;
  const std::size_t capacity_;
  bool listening_ = false;  // set in the constructor, read in OnDone
  std::atomic<int> refs_{1};  // OnDone's, and EndSubscriptions' while it ends the stream
  Mutex mu_;
  std::deque<v1::Update> queue_ FLEETSLAM_GUARDED_BY(mu_);
  uint64_t dropped_ FLEETSLAM_GUARDED_BY(mu_) = 0;
  bool live_ FLEETSLAM_GUARDED_BY(mu_) = false;     // the initial metadata is sent
  bool writing_ FLEETSLAM_GUARDED_BY(mu_) = false;  // a write is in flight
  bool finished_ FLEETSLAM_GUARDED_BY(mu_) = false;
  v1::Update current_;  // the update being written
};

grpc::ServerWriteReactor<v1::Update>* FleetSlamService::Subscribe(grpc::CallbackServerContext* context,
                                                                  const v1::SubscribeRequest* request) {
  return new SubscribeReactor(this, context, *request);
}

void FleetSlamService::EndSubscriptions() {
  std::vector<SubscribeReactor*> open;
  {
    MutexLock lock(&subscribers_mu_);
    for (SubscribeReactor* r : subscribers_) {
      r->Hold();
      open.push_back(r);
    }
  }
  for (SubscribeReactor* r : open) {
    r->End(ToGrpcStatus(Unavailable("the server is shutting down")));
    r->Release();
  }
}

}  // namespace fleetslam
