#include "client/web/subscription_relay.h"

#include <algorithm>
#include <chrono>

namespace fleetslam::web {

SubscriptionRelay::SubscriptionRelay(FleetClient* client, UpdateFanout* fanout) : client_(client), fanout_(fanout) {}

SubscriptionRelay::~SubscriptionRelay() { Stop(); }

void SubscriptionRelay::Start() {
  thread_ = std::thread([this] { Run(); });
}

void SubscriptionRelay::Stop() {
  stopping_ = true;
  {
    MutexLock lock(&mu_);
    if (context_ != nullptr) context_->TryCancel();
    stopped_.NotifyAll();
  }
  if (thread_.joinable()) thread_.join();
}

void SubscriptionRelay::Run() {
  auto wait = std::chrono::milliseconds(500);
  while (!stopping_) {
    grpc::ClientContext context;
    {
      MutexLock lock(&mu_);
      if (stopping_) break;
      context_ = &context;
    }
    v1::SubscribeRequest request;  // every vehicle, every kind
    auto reader = client_->stub()->Subscribe(&context, request);
    // The server sends the initial metadata once the subscription is registered (service.proto).
    reader->WaitForInitialMetadata();
    v1::Update update;
    bool got_any = false;
    fanout_->SetConnection(true, "");
    while (reader->Read(&update)) {
      got_any = true;
      fanout_->Publish(update);
    }
    const Status status = FromGrpcStatus(reader->Finish());
    {
      MutexLock lock(&mu_);
      context_ = nullptr;
    }
    if (stopping_) break;
    fanout_->SetConnection(false, status.ok() ? "the server ended the subscription" : status.ToString());
    if (got_any) wait = std::chrono::milliseconds(500);
    MutexLock lock(&mu_);
    stopped_.WaitUntil(&mu_, std::chrono::steady_clock::now() + wait);
    wait = std::min<std::chrono::milliseconds>(wait * 2, std::chrono::milliseconds(5000));
  }
}

}  // namespace fleetslam::web
