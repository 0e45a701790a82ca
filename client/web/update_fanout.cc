#include "client/web/update_fanout.h"

#include <algorithm>
#include <deque>

#include <google/protobuf/util/json_util.h>
#include <nlohmann/json.hpp>

namespace fleetslam::web {

struct PendingMap {
  double min_x_m = 0.0, min_y_m = 0.0, max_x_m = 0.0, max_y_m = 0.0;
  uint64_t map_version = 0;
};

class UpdateFanout::Subscriber {
 public:
  bool connection_changed = true;
  std::map<std::string, nlohmann::json> poses;  // by vehicle id: the latest
  std::map<std::string, PendingMap> maps;       // by map id
  std::deque<std::string> others;               // SSE text of other update kinds, in order
  uint64_t dropped = 0;                         // updates the server or this fan-out dropped

  bool empty() const { return !connection_changed && poses.empty() && maps.empty() && others.empty(); }
};

std::string SseEvent(const std::string& name, const std::string& json_one_line) {
  return "event: " + name + "\ndata: " + json_one_line + "\n\n";
}

UpdateFanout::UpdateFanout(std::size_t max_pending_other) : max_pending_other_(max_pending_other) {}
UpdateFanout::~UpdateFanout() { Close(); }

std::shared_ptr<UpdateFanout::Subscriber> UpdateFanout::Add() {
  auto subscriber = std::make_shared<Subscriber>();
  MutexLock lock(&mu_);
  subscribers_.insert(subscriber);
  return subscriber;
}

void UpdateFanout::Remove(const std::shared_ptr<Subscriber>& subscriber) {
  MutexLock lock(&mu_);
  subscribers_.erase(subscriber);
}

std::size_t UpdateFanout::subscribers() const {
  MutexLock lock(&mu_);
  return subscribers_.size();
}

void UpdateFanout::Publish(const v1::Update& update) {
  MutexLock lock(&mu_);
  for (const auto& s : subscribers_) {
    s->dropped += update.dropped_before();
    if (update.has_pose()) {
      const v1::PoseUpdate& p = update.pose();
      s->poses[p.vehicle_id()] = {{"vehicle_id", p.vehicle_id()},
                                  {"stamp_ns", p.stamp_ns()},
                                  {"x_m", p.t_world_vehicle().x_m()},
                                  {"y_m", p.t_world_vehicle().y_m()},
                                  {"yaw_rad", p.t_world_vehicle().yaw_rad()},
                                  {"last_processed_seq", p.last_processed_seq()}};
    } else if (update.has_map()) {
      const v1::MapUpdate& m = update.map();
      const v1::Region2D& r = m.changed_region();
      const auto [it, inserted] = s->maps.try_emplace(m.map_id());
      PendingMap& pending = it->second;
      if (inserted) {
        pending = {r.min_x_m(), r.min_y_m(), r.max_x_m(), r.max_y_m(), m.map_version()};
      } else {
        pending.min_x_m = std::min(pending.min_x_m, r.min_x_m());
        pending.min_y_m = std::min(pending.min_y_m, r.min_y_m());
        pending.max_x_m = std::max(pending.max_x_m, r.max_x_m());
        pending.max_y_m = std::max(pending.max_y_m, r.max_y_m());
        pending.map_version = std::max(pending.map_version, m.map_version());
      }
    } else {
      // A kind this page does not draw itself (newer servers): passed on as the proto3 JSON mapping.
      std::string json;
      google::protobuf::util::JsonPrintOptions options;
      options.preserve_proto_field_names = true;
      if (!google::protobuf::util::MessageToJsonString(update, &json, options).ok()) continue;
      if (s->others.size() >= max_pending_other_) {
        s->others.pop_front();
        ++s->dropped;
      }
      s->others.push_back(SseEvent("update", json));
    }
  }
  changed_.NotifyAll();
}

void UpdateFanout::SetConnection(bool connected, const std::string& error) {
  MutexLock lock(&mu_);
  if (connected == connected_ && error == connection_error_) return;
  connected_ = connected;
  connection_error_ = error;
  for (const auto& s : subscribers_) s->connection_changed = true;
  changed_.NotifyAll();
}

std::optional<std::string> UpdateFanout::Next(Subscriber* s, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  MutexLock lock(&mu_);
  while (!closed_ && s->empty()) {
    if (!changed_.WaitUntil(&mu_, deadline)) break;
  }
  if (closed_) return std::nullopt;
  std::string text;
  if (s->connection_changed) {
    const nlohmann::json j = {
        {"connected", connected_}, {"error", connected_ ? "" : connection_error_}, {"dropped", s->dropped}};
    text += SseEvent("server", j.dump());
    s->connection_changed = false;
  }
  for (const auto& [vehicle_id, pose] : s->poses) text += SseEvent("pose", pose.dump());
  s->poses.clear();
  for (const auto& [map_id, m] : s->maps) {
    const nlohmann::json j = {{"map_id", map_id},     {"min_x_m", m.min_x_m}, {"min_y_m", m.min_y_m},
                              {"max_x_m", m.max_x_m}, {"max_y_m", m.max_y_m}, {"map_version", m.map_version}};
    text += SseEvent("map", j.dump());
  }
  s->maps.clear();
  for (auto& other : s->others) text += other;
  s->others.clear();
  return text;
}

void UpdateFanout::Close() {
  MutexLock lock(&mu_);
  closed_ = true;
  changed_.NotifyAll();
}

}  // namespace fleetslam::web
