#include "server/metrics.h"

#include <cctype>
#include <limits>

#include <prometheus/text_serializer.h>

namespace fleetslam {
namespace {

// Ack latencies: from a tenth of a millisecond (an ack of messages the engine queued at once) to the final
// ack's wait for processing (server.processing_timeout_ms, two minutes by default).
const prometheus::Histogram::BucketBoundaries& AckBuckets() {
  static const prometheus::Histogram::BucketBoundaries kBuckets = {
      0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 120};
  return kBuckets;
}

// "INVALID_ARGUMENT" -> "invalid_argument": Prometheus label values are conventionally lower case.
std::string ReasonLabel(StatusCode code) {
  std::string reason = StatusCodeName(code);
  for (char& c : reason) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return reason;
}

prometheus::MetricFamily Family(const std::string& name, const std::string& help, prometheus::MetricType type) {
  prometheus::MetricFamily family;
  family.name = name;
  family.help = help;
  family.type = type;
  return family;
}

prometheus::ClientMetric GaugeMetric(double value, std::vector<prometheus::ClientMetric::Label> labels = {}) {
  prometheus::ClientMetric metric;
  metric.label = std::move(labels);
  metric.gauge.value = value;
  return metric;
}

prometheus::ClientMetric CounterMetric(double value, std::vector<prometheus::ClientMetric::Label> labels) {
  prometheus::ClientMetric metric;
  metric.label = std::move(labels);
  metric.counter.value = value;
  return metric;
}

prometheus::ClientMetric HistogramMetric(const DurationHistogram& h, std::vector<prometheus::ClientMetric::Label> labels) {
  prometheus::ClientMetric metric;
  metric.label = std::move(labels);
  metric.histogram.sample_count = h.count();
  metric.histogram.sample_sum = h.sum_s();
  for (std::size_t k = 0; k < DurationHistogram::kUpperBoundsS.size(); ++k) {
    metric.histogram.bucket.push_back({h.CumulativeCount(k), DurationHistogram::kUpperBoundsS[k]});
  }
  metric.histogram.bucket.push_back({h.count(), std::numeric_limits<double>::infinity()});
  return metric;
}

}  // namespace

ServerMetrics::ServerMetrics(const EngineInterface* engine, const AccessGuard* guard)
    : engine_(engine), guard_(guard), registry_(std::make_shared<prometheus::Registry>()) {
  messages_ = &prometheus::BuildCounter()
                   .Name("fleetslam_ingest_messages_total")
                   .Help(
                       "Ingest `message` requests read, by result: accepted, duplicate (seq already taken; "
                       "acknowledged, not processed again) or rejected (by reason, the code of the rejection or "
                       "of the error that ended the stream)")
                   .Register(*registry_);
  accepted_ = &messages_->Add({{"result", "accepted"}});
  duplicate_ = &messages_->Add({{"result", "duplicate"}});
  active_streams_ = &prometheus::BuildGauge()
                         .Name("fleetslam_ingest_active_streams")
                         .Help("Ingest streams open past their `open` request (one per streaming vehicle)")
                         .Register(*registry_)
                         .Add({});
  auto& latency = prometheus::BuildHistogram()
                      .Name("fleetslam_ingest_ack_latency_seconds")
                      .Help(
                          "Time from reading the frame of the last message an IngestAck covers to handing the "
                          "ack to gRPC; ack=final: the ack after the client half-closed, which waits for "
                          "everything accepted to be stored and processed")
                      .Register(*registry_);
  ack_latency_ = &latency.Add({{"ack", "stream"}}, AckBuckets());
  final_ack_latency_ = &latency.Add({{"ack", "final"}}, AckBuckets());
}

void ServerMetrics::CountRejected(StatusCode code) {
  messages_->Add({{"result", "rejected"}, {"reason", ReasonLabel(code)}}).Increment();
}

void ServerMetrics::ObserveAckLatency(std::chrono::steady_clock::duration latency, bool final_ack) {
  (final_ack ? final_ack_latency_ : ack_latency_)->Observe(std::chrono::duration<double>(latency).count());
}

std::vector<prometheus::MetricFamily> ServerMetrics::Collect() const {
  using prometheus::MetricType;
  std::vector<prometheus::MetricFamily> families = registry_->Collect();

  const std::vector<VehicleStatusInfo> vehicles = engine_->GetVehicleStatus();
  auto count = Family("fleetslam_vehicles", "Vehicles registered with the engine (finished and restored ones too)",
                      MetricType::Gauge);
  count.metric.push_back(GaugeMetric(static_cast<double>(vehicles.size())));
  families.push_back(std::move(count));

  auto queue = Family("fleetslam_queue_depth_messages",
                      "Accepted messages waiting in the vehicle's engine queue, read at the scrape", MetricType::Gauge);
  auto scans = Family("fleetslam_scans_processed_total", "Radar scans the engine processed for the vehicle",
                      MetricType::Counter);
  auto solve =
      Family("fleetslam_pose_graph_last_solve_duration_seconds",
             "Wall time of the vehicle's latest pose-graph optimisation (absent before the first)", MetricType::Gauge);
  auto loop = Family("fleetslam_pose_graph_last_loop_search_duration_seconds",
                     "Wall time of the vehicle's latest loop-closure search round (absent before the first)",
                     MetricType::Gauge);
  auto solves = Family("fleetslam_pose_graph_solve_duration_seconds",
                       "Wall time of each of the vehicle's pose-graph optimisations", MetricType::Histogram);
  auto searches = Family("fleetslam_pose_graph_loop_search_duration_seconds",
                         "Wall time of each of the vehicle's loop-closure search rounds", MetricType::Histogram);
  for (const VehicleStatusInfo& v : vehicles) {
    const std::vector<prometheus::ClientMetric::Label> label = {{"vehicle_id", v.vehicle.vehicle_id}};
    if (v.pose_graph) {
      solves.metric.push_back(HistogramMetric(v.pose_graph->optimization_durations, label));
      searches.metric.push_back(HistogramMetric(v.pose_graph->loop_search_durations, label));
    }
    queue.metric.push_back(GaugeMetric(static_cast<double>(v.queue_depth), label));
    scans.metric.push_back(CounterMetric(static_cast<double>(v.scans_processed), label));
    if (v.pose_graph && v.pose_graph->optimizations > 0) {
      solve.metric.push_back(GaugeMetric(v.pose_graph->last_optimization_wall_s, label));
    }
    if (v.pose_graph && v.pose_graph->loop_searches > 0) {
      loop.metric.push_back(GaugeMetric(v.pose_graph->last_loop_search_wall_s, label));
    }
  }
  for (auto* f : {&queue, &scans, &solve, &loop, &solves, &searches}) families.push_back(std::move(*f));

  auto tiles = Family("fleetslam_map_tiles", "Tiles of the map's global occupancy grid", MetricType::Gauge);
  auto memory = Family("fleetslam_map_memory_bytes", "Memory of the map's global occupancy grid", MetricType::Gauge);
  for (const MapStatusInfo& m : engine_->GetMapStatus()) {
    const std::vector<prometheus::ClientMetric::Label> label = {{"map_id", m.map_id}};
    tiles.metric.push_back(GaugeMetric(static_cast<double>(m.tiles), label));
    memory.metric.push_back(GaugeMetric(static_cast<double>(m.memory_bytes), label));
  }
  families.push_back(std::move(tiles));
  families.push_back(std::move(memory));

  if (guard_) {
    const v1::SecurityStatus security = guard_->ToStatusProto();
    auto refused =
        Family("fleetslam_rpc_refused_total",
               "Calls the access guard refused before they reached the engine, by gRPC code", MetricType::Counter);
    refused.metric.push_back(
        CounterMetric(static_cast<double>(security.unauthenticated()), {{"code", "unauthenticated"}}));
    refused.metric.push_back(
        CounterMetric(static_cast<double>(security.permission_denied()), {{"code", "permission_denied"}}));
    families.push_back(std::move(refused));
  }
  return families;
}

std::string ServerMetrics::ToText() const { return prometheus::TextSerializer().Serialize(Collect()); }

}  // namespace fleetslam
