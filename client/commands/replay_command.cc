// `fleetslam register` and `fleetslam replay`: vehicles and their recorded data into a server.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "api/translate.h"
#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/log_file.h"
#include "client/log_source.h"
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
  uint64_t total = 0;
  {
    v1::LogRecord record;
    while ((*reader)->Next(&record)) ++total;
    if (!(*reader)->status().ok()) return Fail("replay", (*reader)->status());
  }
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  if (const int rc = RegisterAll(client.get(), header, o.vehicles, g.json || !o.progress); rc != 0) return rc;

  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = static_cast<std::size_t>(header.vehicles_size());
  std::vector<StreamProgress> progress(n);
  std::vector<StreamReport> reports(n);
  std::vector<std::thread> threads;
  StreamOptions options;
  options.rate = o.rate;
  options.max_in_flight = o.max_in_flight;
  options.max_attempts = o.max_attempts;
  options.backoff_max = std::chrono::milliseconds(o.backoff_max_ms);
  for (std::size_t i = 0; i < n; ++i) {
    threads.emplace_back([&, i, options]() mutable {
      const std::string& log_id = header.vehicles(static_cast<int>(i)).vehicle_id();
      options.registration = RegistrationFor(header, static_cast<int>(i), o.vehicles);
      LogVehicleSource source(o.log, log_id);
      reports[i] = client->StreamVehicle(log_id + o.vehicles.id_suffix, &source, options, &progress[i]);
    });
  }
  const bool bar = o.progress && !g.json && isatty(STDERR_FILENO);
  std::atomic<bool> done{false};
  std::thread ticker([&] {
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (!bar) continue;
      uint64_t sent = 0, rejected = 0;
      for (const auto& p : progress) {
        sent += p.sent;
        rejected += p.rejected;
      }
      const double frac = total ? static_cast<double>(sent) / static_cast<double>(total) : 1.0;
      const int width = 30, filled = static_cast<int>(frac * width);
      std::fprintf(stderr, "\r[%-*s] %5.1f%%  %llu/%llu messages  %llu rejected", width,
                   std::string(static_cast<std::size_t>(filled), '#').c_str(), 100.0 * frac,
                   static_cast<unsigned long long>(sent), static_cast<unsigned long long>(total),
                   static_cast<unsigned long long>(rejected));
    }
  });
  for (auto& t : threads) t.join();
  done = true;
  ticker.join();
  if (bar) std::fprintf(stderr, "\n");
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The log's messages that the server acknowledged (each vehicle's up to its acknowledged seq).
  std::map<std::string, uint64_t> acknowledged_seq;
  for (std::size_t i = 0; i < n; ++i) {
    acknowledged_seq[header.vehicles(static_cast<int>(i)).vehicle_id()] = reports[i].acknowledged_seq();
  }
  uint64_t acknowledged = 0;
  if (auto again = LogReader::Open(o.log); again.ok()) {
    v1::LogRecord record;
    while ((*again)->Next(&record)) {
      const auto it = acknowledged_seq.find(record.vehicle_id());
      if (it != acknowledged_seq.end() && record.message().seq() <= it->second) ++acknowledged;
    }
  }
  int rc = 0;
  uint64_t sent = 0, rejected = 0, skipped = 0;
  nlohmann::json per_vehicle = nlohmann::json::object();
  std::vector<float> all_latencies_ms;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string id = header.vehicles(static_cast<int>(i)).vehicle_id() + o.vehicles.id_suffix;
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
    PrintJson({{"log", o.log}, {"messages", total}, {"sent", sent}, {"acknowledged", acknowledged},
               {"rejected", rejected},
               {"skipped_already_accepted", skipped}, {"wall_s", wall_s}, {"vehicles", per_vehicle},
               {"ack_latency_ms", latency}});
  } else {
    // What the server acknowledged (durably when it says so), not what was written to the socket.
    std::printf("acknowledged %llu of %llu messages%s for %zu vehicles in %.2f s (%llu sent, %llu rejected, "
                "%llu already accepted)\n",
                static_cast<unsigned long long>(acknowledged), static_cast<unsigned long long>(total),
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
