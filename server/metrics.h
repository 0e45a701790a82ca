// The server's Prometheus metrics (docs/operations.md lists them): what the gRPC layer counts itself (Ingest
// message results, open streams, ack latency) in a prometheus::Registry, and what the engine and the access
// guard already report (vehicles, queue depths, last solve and loop-search times, map tiles and memory, refused
// calls), read from them at each scrape. The engine knows nothing of Prometheus: this file translates.
//
// ServerMetrics is a prometheus::Collectable: server_main.cc registers it with an Exposer when
// server.metrics_listen is set. Counting costs an atomic add whether or not anyone scrapes.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <prometheus/collectable.h>
#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include "core/common/status.h"
#include "core/engine/engine_interface.h"
#include "server/access_guard.h"

namespace fleetslam {

class ServerMetrics final : public prometheus::Collectable {
 public:
  // `engine` and `guard` are read at each scrape (not owned; `guard` may be null: no refusal counts).
  ServerMetrics(const EngineInterface* engine, const AccessGuard* guard);

  // fleetslam_ingest_messages_total: one per `message` request read on an Ingest stream.
  void CountAccepted() { accepted_->Increment(); }
  void CountDuplicate() { duplicate_->Increment(); }
  // `code`: why (the rejection's code in the ack, or the code that ended the stream), as label `reason`.
  void CountRejected(StatusCode code);

  // fleetslam_ingest_active_streams: Ingest streams past `open` (the vehicle's stream slot taken).
  void StreamOpened() { active_streams_->Increment(); }
  void StreamClosed() { active_streams_->Decrement(); }

  // fleetslam_ingest_ack_latency_seconds: from reading the frame of the last message an ack covers to handing
  // the ack to gRPC. `final_ack`: the ack after the client half-closed, which waits for processing first.
  void ObserveAckLatency(std::chrono::steady_clock::duration latency, bool final_ack);

  // Everything, in exposition order: the registry's families, then those read from the engine and the guard.
  std::vector<prometheus::MetricFamily> Collect() const override;
  // Collect() in the Prometheus text format (tests, debugging).
  std::string ToText() const;

 private:
  const EngineInterface* const engine_;  // not owned
  const AccessGuard* const guard_;       // not owned; may be null
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* messages_;
  prometheus::Counter* accepted_;
  prometheus::Counter* duplicate_;
  prometheus::Gauge* active_streams_;
  prometheus::Histogram* ack_latency_;
  prometheus::Histogram* final_ack_latency_;
};

}  // namespace fleetslam
