// `fleetslam register` and `fleetslam replay`: vehicles and their recorded data into a server.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "api/translate.h"
#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/log_file.h"
#include "client/log_source.h"
#include "client/progress.h"
#include "core/config/vehicle_config.h"

namespace fleetslam::cli {
namespace {

// Acknowledgement latencies: exact percentiles, and a histogram with fixed log-spaced buckets (20 per
// decade from 1 us) that summaries of several replays can be merged with (bench/run.sh does).
constexpr double kHistogramFirstMs = 0.001;
constexpr int kHistogramBucketsPerDecade = 20;

nlohmann::json LatencySummary(std::vector<float> ms) {
  nlohmann::json j = {{"count", ms.size()}};
  if (ms.empty()) return j;
  std::sort(ms.begin(), ms.end());
  auto pct = [&](double q) {  // nearest rank
    const std::size_t rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(ms.size())));
    return static_cast<double>(ms[std::min(ms.size() - 1, rank == 0 ? 0 : rank - 1)]);
  };
  double sum = 0.0;
  for (float v : ms) sum += v;
  j["mean"] = sum / static_cast<double>(ms.size());
  j["p50"] = pct(0.50);
  j["p90"] = pct(0.90);
  j["p99"] = pct(0.99);
  j["max"] = static_cast<double>(ms.back());
  std::map<int, uint64_t> buckets;
  for (float v : ms) {
    const double x = std::max(static_cast<double>(v), kHistogramFirstMs);
    ++buckets[static_cast<int>(std::floor(std::log10(x / kHistogramFirstMs) * kHistogramBucketsPerDecade))];
  }
  nlohmann::json hist = nlohmann::json::array();  // [[upper edge ms, count], ...] for non-empty buckets
  for (const auto& [b, n] : buckets) {
    hist.push_back({kHistogramFirstMs * std::pow(10.0, static_cast<double>(b + 1) / kHistogramBucketsPerDecade), n});
  }
  j["histogram"] = std::move(hist);
  return j;
}

v1::RegisterVehicleRequest RegistrationFor(const v1::LogHeader& header, int vehicle,
                                           const LogVehicleOptions& options) {
  v1::RegisterVehicleRequest request = LogRegistration(header, vehicle);
  *request.mutable_vehicle() = ApplyLogVehicleOptions(request.vehicle(), options);
  return request;
}

// A vehicle's messages as they go to its stream, noting the latest one's stamp (the progress line's data time).
class StampNotingSource final : public MessageSource {
 public:
  StampNotingSource(MessageSource* source, std::atomic<int64_t>* stamp_ns) : source_(source), stamp_ns_(stamp_ns) {}
  Status Restart() override { return source_->Restart(); }
  bool Next(v1::SensorMessage* message) override {
    if (!source_->Next(message)) return false;
    *stamp_ns_ = message->stamp_ns();
    return true;
  }
  Status status() const override { return source_->status(); }

 private:
  MessageSource* source_;
  std::atomic<int64_t>* stamp_ns_;
};

// Only the messages whose payload is one of `payloads` (the oneof's field names).
class PayloadFilterSource final : public MessageSource {
 public:
  PayloadFilterSource(MessageSource* source, std::set<int> payload_cases)
      : source_(source), payload_cases_(std::move(payload_cases)) {}
  Status Restart() override { return source_->Restart(); }
  bool Next(v1::SensorMessage* message) override {
    while (source_->Next(message)) {
      if (payload_cases_.count(static_cast<int>(message->payload_case())) > 0) return true;
    }
    return false;
  }
  Status status() const override { return source_->status(); }

 private:
  MessageSource* source_;
  std::set<int> payload_cases_;
};

// The oneof cases named by --sensors, or INVALID_ARGUMENT naming the unknown one.
StatusOr<std::set<int>> PayloadCases(const std::vector<std::string>& names) {
  const auto* oneof = v1::SensorMessage::descriptor()->FindOneofByName("payload");
  std::set<int> cases;
  for (const std::string& name : names) {
    const google::protobuf::FieldDescriptor* field = nullptr;
    for (int k = 0; k < oneof->field_count(); ++k) {
      if (oneof->field(k)->name() == name) field = oneof->field(k);
    }
    if (field == nullptr) {
      std::string known;
      for (int k = 0; k < oneof->field_count(); ++k) known += (k ? ", " : "") + oneof->field(k)->name();
      return InvalidArgument("--sensors: unknown payload \"" + name + "\" (one of " + known + ")");
    }
    cases.insert(field->number());
  }
  return cases;
}

int RegisterAll(FleetClient* client, const v1::LogHeader& header, const LogVehicleOptions& options, bool quiet) {
  for (int i = 0; i < header.vehicles_size(); ++i) {
    const v1::RegisterVehicleRequest request = RegistrationFor(header, i, options);
    const auto r = client->RegisterVehicle(request);
    if (!r.ok()) return Fail("register " + request.vehicle().vehicle_id(), r.status());
    if (!quiet) {
      std::fprintf(stderr, "%s %s (last accepted seq %llu)\n", r->created() ? "registered" : "already registered",
                   request.vehicle().vehicle_id().c_str(), static_cast<unsigned long long>(r->last_accepted_seq()));
    }
  }
  return 0;
}

}  // namespace

v1::Vehicle ApplyLogVehicleOptions(v1::Vehicle vehicle, const LogVehicleOptions& options) {
  vehicle.set_vehicle_id(vehicle.vehicle_id() + options.id_suffix);
  if (options.localize) vehicle.set_mode(v1::SESSION_MODE_LOCALIZATION);
  return vehicle;
}

int Register(const Global& g, const std::string& vehicle_file, const std::string& from_log) {
  if (vehicle_file.empty() == from_log.empty()) {
    return Fail("register", InvalidArgument("give exactly one of --vehicle FILE.yaml or --from-log LOG")) + 1;
  }
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  if (!from_log.empty()) {
    auto reader = LogReader::Open(from_log);
    if (!reader.ok()) return Fail("register", reader.status());
    return RegisterAll(client.get(), (*reader)->header(), {}, g.json);
  }
  const auto vehicle = LoadVehicleYaml(vehicle_file);
  if (!vehicle.ok()) return Fail("register", vehicle.status());
  v1::RegisterVehicleRequest request;
  *request.mutable_vehicle() = ToProto(*vehicle);
  const auto r = client->RegisterVehicle(request);
  if (!r.ok()) return Fail("register " + vehicle->vehicle_id, r.status());
  if (g.json) PrintMessageJson(*r, {{"vehicle_id", vehicle->vehicle_id}});
  else std::printf("%s %s\n", r->created() ? "registered" : "already registered", vehicle->vehicle_id.c_str());
  return 0;
}

int Replay(const Global& g, const ReplayOptions& o) {
  auto reader = LogReader::Open(o.log);
  if (!reader.ok()) return Fail("replay", reader.status());
  const v1::LogHeader header = (*reader)->header();
  const auto extent = ScanLog(o.log);
  if (!extent.ok()) return Fail("replay", extent.status());
  const uint64_t total = extent->records;
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  if (o.copies < 1) return Fail("replay", InvalidArgument("--copies must be at least 1")) + 1;
  std::optional<std::set<int>> payloads;
  if (!o.sensors.empty()) {
    auto cases = PayloadCases(o.sensors);
    if (!cases.ok()) return Fail("replay", cases.status()) + 1;
    payloads = std::move(*cases);
  }
  // One stream per vehicle of the log and copy.
  const std::size_t vehicles = static_cast<std::size_t>(header.vehicles_size());
  const std::size_t copies = static_cast<std::size_t>(o.copies);
  std::vector<LogVehicleOptions> copy_options(copies, o.vehicles);
  if (copies > 1) {
    for (std::size_t c = 0; c < copies; ++c) copy_options[c].id_suffix += "-" + std::to_string(c + 1);
  }
  for (const LogVehicleOptions& options : copy_options) {
    if (const int rc = RegisterAll(client.get(), header, options, g.json || !o.progress || copies > 1); rc != 0) {
      return rc;
    }
  }

  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = vehicles * copies;  // stream s: vehicle s % vehicles of copy s / vehicles
  const auto vehicle_of = [&](std::size_t s) { return static_cast<int>(s % vehicles); };
  const auto stream_id = [&](std::size_t s) {
    return header.vehicles(vehicle_of(s)).vehicle_id() + copy_options[s / vehicles].id_suffix;
  };
  std::vector<StreamProgress> progress(n);
  std::vector<std::atomic<int64_t>> streamed_stamp_ns(n);  // of each stream's latest message handed to it
  for (auto& stamp : streamed_stamp_ns) stamp = extent->first_stamp_ns;
  std::vector<StreamReport> reports(n);
  std::vector<std::thread> threads;
  StreamOptions options;
  options.rate = o.rate;
  options.max_in_flight = o.max_in_flight;
  options.max_attempts = o.max_attempts;
  options.backoff_max = std::chrono::milliseconds(o.backoff_max_ms);
  for (std::size_t i = 0; i < n; ++i) {
    threads.emplace_back([&, i, options]() mutable {
      const std::string& log_id = header.vehicles(vehicle_of(i)).vehicle_id();
      options.registration = RegistrationFor(header, vehicle_of(i), copy_options[i / vehicles]);
      LogVehicleSource log_source(o.log, log_id);
      PayloadFilterSource filtered(&log_source, payloads.value_or(std::set<int>{}));
      MessageSource* source = payloads ? static_cast<MessageSource*>(&filtered) : &log_source;
      StampNotingSource noted(source, &streamed_stamp_ns[i]);
      reports[i] = client->StreamVehicle(stream_id(i), &noted, options, &progress[i]);
    });
  }
  // Messages sent of the log's, and the data time of the vehicle furthest behind.
  ProgressLine bar("replay", "messages", o.progress && ProgressLine::TerminalWanted(g.json));
  bar.Follow([&] {
    ProgressCounts counts{0, total * copies, extent->span_s(), extent->span_s()};  // all payloads (--sensors: fewer)
    for (std::size_t i = 0; i < n; ++i) {
      counts.done += progress[i].sent;
      counts.data_s = std::min(counts.data_s, static_cast<double>(streamed_stamp_ns[i] - extent->first_stamp_ns) * 1e-9);
    }
    return counts;
  });
  for (auto& t : threads) t.join();
  bar.Finish();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The log's messages that the server acknowledged (each stream's up to its acknowledged seq), of the payloads
  // streamed.
  std::map<std::string, std::vector<uint64_t>> acknowledged_seq;  // log vehicle id -> per copy
  for (std::size_t i = 0; i < n; ++i) {
    auto& per_copy = acknowledged_seq[header.vehicles(vehicle_of(i)).vehicle_id()];
    per_copy.resize(copies, 0);
    per_copy[i / vehicles] = reports[i].acknowledged_seq();
  }
  uint64_t acknowledged = 0;
  uint64_t offered = 0;  // the log's messages of the payloads streamed, times the copies
  if (auto again = LogReader::Open(o.log); again.ok()) {
    v1::LogRecord record;
    while ((*again)->Next(&record)) {
      if (payloads && payloads->count(static_cast<int>(record.message().payload_case())) == 0) continue;
      const auto it = acknowledged_seq.find(record.vehicle_id());
      if (it == acknowledged_seq.end()) continue;
      offered += copies;
      for (uint64_t seq : it->second) acknowledged += record.message().seq() <= seq ? 1 : 0;
    }
  }
  int rc = 0;
  uint64_t sent = 0, rejected = 0, skipped = 0;
  nlohmann::json per_vehicle = nlohmann::json::object();
  std::vector<float> all_latencies_ms;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string id = stream_id(i);
    const StreamReport& r = reports[i];
    if (!r.status.ok()) rc = Fail("replay " + id, r.status);
    sent += r.sent;
    rejected += r.rejections.size();
    skipped += r.skipped_already_accepted;
    per_vehicle[id] = {{"sent", r.sent}, {"rejected", r.rejections.size()}, {"duplicates", r.duplicates},
                       {"skipped_already_accepted", r.skipped_already_accepted},
                       {"last_processed_seq", r.last_processed_seq}, {"last_accepted_seq", r.last_accepted_seq},
                       {"last_stored_seq", r.last_stored_seq}, {"durable", r.durable},
                       {"acknowledged_seq", r.acknowledged_seq()}, {"reconnects", r.reconnects},
                       {"status", r.status.ToString()},
                       {"ack_latency_ms", LatencySummary(r.ack_latency_ms)}};
    per_vehicle[id]["ack_latency_ms"].erase("histogram");
    all_latencies_ms.insert(all_latencies_ms.end(), r.ack_latency_ms.begin(), r.ack_latency_ms.end());
    for (std::size_t k = 0; k < r.rejections.size() && k < 5; ++k) {
      std::fprintf(stderr, "fleetslam: replay %s: rejected seq %llu: %s\n", id.c_str(),
                   static_cast<unsigned long long>(r.rejections[k].seq()), r.rejections[k].message().c_str());
    }
    if (o.finish && r.status.ok()) {
      const auto f = client->FinishTrajectory(id);
      if (!f.ok()) rc = Fail("finish " + id, f.status());
    }
  }
  if (rc == 0 && rejected > 0) rc = 3;
  const nlohmann::json latency = LatencySummary(all_latencies_ms);
  if (g.json) {
    PrintJson({{"log", o.log}, {"messages", offered}, {"streams", n}, {"sent", sent}, {"acknowledged", acknowledged},
               {"rejected", rejected},
               {"skipped_already_accepted", skipped}, {"wall_s", wall_s}, {"vehicles", per_vehicle},
               {"ack_latency_ms", latency}});
  } else {
    // What the server acknowledged (durably when it says so), not what was written to the socket.
    std::printf("acknowledged %llu of %llu messages%s for %zu vehicles in %.2f s (%llu sent, %llu rejected, "
                "%llu already accepted)\n",
                static_cast<unsigned long long>(acknowledged), static_cast<unsigned long long>(offered),
                std::all_of(reports.begin(), reports.end(), [](const StreamReport& r) { return r.durable; })
                    ? " durably"
                    : "",
                n, wall_s, static_cast<unsigned long long>(sent), static_cast<unsigned long long>(rejected),
                static_cast<unsigned long long>(skipped));
    if (!all_latencies_ms.empty()) {
      std::printf("acknowledgement latency: p50 %.2f ms, p99 %.2f ms, max %.2f ms\n", latency["p50"].get<double>(),
                  latency["p99"].get<double>(), latency["max"].get<double>());
    }
  }
  return rc;
}

}  // namespace fleetslam::cli
