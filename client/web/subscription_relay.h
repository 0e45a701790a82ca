// The one Subscribe stream of `fleetslam web`: a thread that reads the gRPC server's pose and map updates and
// hands them to the UpdateFanout (the pages' SSE connections), reconnecting with a growing wait (0.5 s up to
// 5 s) when the server is unreachable, and telling the pages whether it is connected.
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "client/fleet_client.h"
#include "client/web/update_fanout.h"
#include "core/common/mutex.h"

namespace fleetslam::web {

class SubscriptionRelay {
 public:
  SubscriptionRelay(FleetClient* client, UpdateFanout* fanout);
  ~SubscriptionRelay();  // Stop()

  void Start();
  // Cancels the stream and joins the thread.
  void Stop() FLEETSLAM_EXCLUDES(mu_);

 private:
  void Run();

  FleetClient* client_;
  UpdateFanout* fanout_;
  std::atomic<bool> stopping_{false};
  Mutex mu_;
  CondVar stopped_;
  grpc::ClientContext* context_ FLEETSLAM_GUARDED_BY(mu_) = nullptr;  // the running stream's, to cancel it
  std::thread thread_;
};

}  // namespace fleetslam::web
