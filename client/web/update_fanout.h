// The Subscribe stream fanned out to the web page's Server-Sent-Event connections (`fleetslam web`,
// GET /api/events). Each connection is a Subscriber with its own pending set, coalesced so that a slow page
// never falls behind: the latest pose of each vehicle that moved, one map event per map (the union of the
// regions changed since the page's last read, the latest version), whether the gRPC server is reachable, and
// every update of another kind in order (bounded; the oldest dropped).
#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "core/common/mutex.h"
#include "fleetslam/v1/service.pb.h"

namespace fleetslam::web {

class UpdateFanout {
 public:
  class Subscriber;

  explicit UpdateFanout(std::size_t max_pending_other = 256);
  ~UpdateFanout();

  // A new connection; it first gets the connection state.
  std::shared_ptr<Subscriber> Add() FLEETSLAM_EXCLUDES(mu_);
  void Remove(const std::shared_ptr<Subscriber>& subscriber) FLEETSLAM_EXCLUDES(mu_);
  std::size_t subscribers() const FLEETSLAM_EXCLUDES(mu_);

  void Publish(const v1::Update& update) FLEETSLAM_EXCLUDES(mu_);
  // The gRPC Subscribe stream is up (connected) or not (`error` says why).
  void SetConnection(bool connected, const std::string& error) FLEETSLAM_EXCLUDES(mu_);

  // Waits up to `timeout` for something pending, and returns it as SSE text ("event: pose\ndata: {...}\n\n" per
  // event; "" when nothing came), or nullopt once Close() was called.
  std::optional<std::string> Next(Subscriber* subscriber, std::chrono::milliseconds timeout) FLEETSLAM_EXCLUDES(mu_);
  // Wakes every waiting Next (they return nullopt from now on).
  void Close() FLEETSLAM_EXCLUDES(mu_);

 private:
  std::size_t max_pending_other_;
  mutable Mutex mu_;
  CondVar changed_;
  bool closed_ FLEETSLAM_GUARDED_BY(mu_) = false;
  bool connected_ FLEETSLAM_GUARDED_BY(mu_) = false;
  std::string connection_error_ FLEETSLAM_GUARDED_BY(mu_) = "connecting";
  std::set<std::shared_ptr<Subscriber>> subscribers_ FLEETSLAM_GUARDED_BY(mu_);
};

// One SSE event: "event: NAME\ndata: JSON\n\n" (the JSON on one line).
std::string SseEvent(const std::string& name, const std::string& json_one_line);

}  // namespace fleetslam::web
