// FleetSlamService::Subscribe: pushes pose, map and warning updates until the client cancels or the server stops.
#include <deque>
#include <set>

#include "api/translate.h"
#include "core/common/mutex.h"
#include "server/fleetslam_service.h"
#include "server/grpc_status.h"

namespace fleetslam {
namespace {

// Buffers updates for one subscriber; when full the oldest is dropped and counted.
class UpdateQueue final : public EngineListener {
 public:
  UpdateQueue(const v1::SubscribeRequest& request, std::size_t capacity)
      : vehicles_(request.vehicle_ids().begin(), request.vehicle_ids().end()), capacity_(capacity) {
    for (int k : request.kinds()) kinds_.insert(k);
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

  // Waits up to `timeout` for an update; false if none came.
  bool Pop(std::chrono::milliseconds timeout, v1::Update* out) FLEETSLAM_EXCLUDES(mu_) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    MutexLock lock(&mu_);
    while (queue_.empty()) {
      if (!pushed_.WaitUntil(&mu_, deadline) && queue_.empty()) return false;
    }
    *out = std::move(queue_.front());
    queue_.pop_front();
    out->set_dropped_before(dropped_);
    dropped_ = 0;
    return true;
  }

 private:
  bool Wants(int kind) const { return kinds_.empty() || kinds_.count(kind) > 0; }
  void Push(v1::Update u) FLEETSLAM_EXCLUDES(mu_) {
    {
      MutexLock lock(&mu_);
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(std::move(u));
    }
    pushed_.NotifyOne();
  }

  const std::set<std::string> vehicles_;
  std::set<int> kinds_;
  const std::size_t capacity_;
  Mutex mu_;
  CondVar pushed_;
  std::deque<v1::Update> queue_ FLEETSLAM_GUARDED_BY(mu_);
  uint64_t dropped_ FLEETSLAM_GUARDED_BY(mu_) = 0;
};

}  // namespace

grpc::Status FleetSlamService::Subscribe(grpc::ServerContext* context, const v1::SubscribeRequest* request,
                                         grpc::ServerWriter<v1::Update>* writer) {
  if (Status denied = Allow(context, Action::kSubscribe, AccessTarget{}); !denied.ok()) return ToGrpcStatus(denied);
  for (int k : request->kinds()) {
    if (k != v1::UPDATE_KIND_POSE && k != v1::UPDATE_KIND_MAP && k != v1::UPDATE_KIND_WARNINGS) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "kinds: unknown update kind " + std::to_string(k));
    }
  }
  UpdateQueue queue(*request, static_cast<std::size_t>(options_.subscriber_queue));
  engine_->AddListener(&queue);
  // Initial metadata tells the client the subscription is live: every update after it is delivered.
  writer->SendInitialMetadata();
  v1::Update update;
  while (!context->IsCancelled() && !shutting_down_) {
    if (!queue.Pop(std::chrono::milliseconds(200), &update)) continue;
    if (!writer->Write(update)) break;
  }
  engine_->RemoveListener(&queue);
  if (shutting_down_) return grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down");
  return grpc::Status::OK;
}

}  // namespace fleetslam
