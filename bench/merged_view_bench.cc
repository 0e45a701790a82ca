// GetMergedView's cost for 10 vehicles within 100 m (issue 17: < 10 ms p99), reported as p50 / p99 of single
// calls after one warm-up call (counters p50_ms, p99_ms; docs/performance.md):
// - BM_BuildMergedView: the pure component (core/engine/merged_view.h) on ten full live grids (500 x 500 cells,
//   a third of them known) and ten tracks per vehicle, radius 100 m: resampling and fusing the grids dominates;
// - BM_EngineGetMergedView/0: FleetEngine::GetMergedView on ten simulated cars (two lanes, 20 m apart, 15 s
//   driven and processed), the engine idle: reading the published views, then the build;
// - BM_EngineGetMergedView/1: the same while the engine's workers process the next 25 s of all ten cars as
//   fast as they can (the queries compete with them for the two cores; fed_throughout = 1 when the feed
//   outlasted the measurement).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "core/common/time.h"
#include "core/engine/fleet_engine.h"
#include "core/engine/merged_view.h"
#include "tools/sim/default_rig.h"
#include "tools/sim/scenarios/builders.h"
#include "tools/sim/simulator.h"

namespace fleetslam {
namespace {

constexpr int kVehicles = 10;
constexpr double kRadiusM = 100.0;

// p50 and p99 of the calls' wall times as counters.
class Percentiles {
 public:
  template <typename Call>
  void Time(Call call) {
    const auto start = std::chrono::steady_clock::now();
    call();
    ms_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  void Report(benchmark::State& state) {
    std::sort(ms_.begin(), ms_.end());
    const auto at = [this](double q) {
      return ms_[std::min(ms_.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms_.size())))];
    };
    state.counters["p50_ms"] = at(0.5);
    state.counters["p99_ms"] = at(0.99);
    state.counters["max_ms"] = ms_.back();
  }

 private:
  std::vector<double> ms_;
};

MergedViewSource SyntheticVehicle(int k, std::mt19937* rng) {
  MergedViewSource s;
  s.vehicle_id = "car-" + std::to_string(k);
  s.frame = "map";
  VehicleSurroundings v;
  const Eigen::Vector2d p(20.0 * (k % 5) - 40.0, k < 5 ? 1.75 : -1.75);
  v.pose = {SecondsToNanos(100.0), Rigid2d(p, 0.01 * k)};
  v.motion.velocity_vehicle_mps = {10.0, 0.0};
  auto window = std::make_shared<LiveGridWindow>();
  window->resolution_m = 0.2;
  window->size_cells = 500;
  window->min = {static_cast<int64_t>(p.x() / 0.2) - 250, static_cast<int64_t>(p.y() / 0.2) - 250};
  window->stamp_ns = v.pose.stamp_ns;
  window->log_odds.assign(500 * 500, 0.0f);
  std::uniform_real_distribution<float> l(-2.0f, 2.0f);
  for (std::size_t i = 0; i < window->log_odds.size(); i += 3) window->log_odds[i] = l(*rng);
  v.live_grid = std::move(window);
  for (int t = 0; t < 10; ++t) {
    WorldObject o;
    o.id = static_cast<uint64_t>(t + 1);
    o.stamp_ns = v.pose.stamp_ns - SecondsToNanos(0.05);
    o.T_world_object = Rigid2d(p + Eigen::Vector2d(10.0 + 7.0 * t, 4.0 * (t % 3) - 4.0), 0.0);
    o.velocity_world_mps = {8.0, 0.0};
    o.length_m = 4.0;
    o.width_m = 1.8;
    o.covariance_world = Eigen::Matrix4d::Identity();
    v.objects.push_back(o);
  }
  s.surroundings = std::move(v);
  return s;
}

void BM_BuildMergedView(benchmark::State& state) {
  std::mt19937 rng(1);
  std::vector<MergedViewSource> others;
  for (int k = 0; k < kVehicles; ++k) others.push_back(SyntheticVehicle(k, &rng));
  const MergedViewSource ego = others[2];
  others.erase(others.begin() + 2);
  (void)BuildMergedView(ego, others, kRadiusM, MergedViewOptions{}, LiveGridOptions{});  // warm-up (first allocations)
  Percentiles p;
  for (auto _ : state) {
    p.Time([&] {
      auto view = BuildMergedView(ego, others, kRadiusM, MergedViewOptions{}, LiveGridOptions{});
      benchmark::DoNotOptimize(view);
    });
  }
  p.Report(state);
}
BENCHMARK(BM_BuildMergedView)->Iterations(500)->Unit(benchmark::kMillisecond)->UseRealTime();

// Ten cars on two lanes of a straight road between walls and poles, 20 m apart, at 10 m/s.
sim::Scenario TwoLanes(double duration_s) {
  sim::Scenario s;
  s.name = "two-lanes";
  s.duration_s = duration_s;
  s.origin = GeodeticPoint{57.7089, 11.9746, 0.0};
  for (const double y : {-8.0, 8.0}) {
    sim::build::AddWallsAlong({{-50.0, y}, {800.0, y}}, 10.0, 10.0, sim::ObjectKind::kBarrier, &s.world);
  }
  for (double x = -40.0; x < 800.0; x += 15.0) {
    s.world.poles.push_back({{x, 6.0}, 0.12, 5.0, sim::ObjectKind::kLightPost});
    s.world.poles.push_back({{x + 7.0, -6.0}, 0.12, 5.0, sim::ObjectKind::kLightPost});
  }
  for (int k = 0; k < kVehicles; ++k) {
    const double y = k < kVehicles / 2 ? 1.75 : -1.75;
    const sim::Path lane = sim::Path(Rigid2d({0.0, y}, 0.0)).Straight(800.0).SetOpen();
    s.vehicles.push_back(sim::build::MakeConstantSpeedVehicle(sim::DefaultCarRig("car-" + std::to_string(k)), lane,
                                                              20.0 * (k % (kVehicles / 2)) + 10.0 * (k / 5), 10.0));
  }
  return s;
}

void BM_EngineGetMergedView(benchmark::State& state) {
  const bool streaming = state.range(0) != 0;
  const sim::Scenario scenario = TwoLanes(40.0);
  const sim::SimOutput drive = sim::Simulate(scenario, 1);
  FleetEngine engine{EngineOptions{}};
  for (const auto& v : scenario.vehicles) (void)engine.RegisterVehicle(v.vehicle, scenario.origin);
  const int64_t split_ns = drive.records.front().message.stamp_ns + SecondsToNanos(15.0);
  std::size_t next = 0;
  for (; next < drive.records.size() && drive.records[next].message.stamp_ns < split_ns; ++next) {
    (void)engine.Accept(drive.records[next].vehicle_id, drive.records[next].message, Backpressure::kWait);
  }
  for (const auto& v : scenario.vehicles) (void)engine.WaitProcessed(v.vehicle.vehicle_id, std::chrono::minutes(5));
  std::atomic<bool> feeding{streaming};
  std::thread feeder;
  if (streaming) {
    feeder = std::thread([&] {
      for (std::size_t i = next; i < drive.records.size(); ++i) {
        (void)engine.Accept(drive.records[i].vehicle_id, drive.records[i].message, Backpressure::kWait);
      }
      feeding = false;
    });
  }
  const std::string ego = "car-2";
  (void)engine.GetMergedView(ego, kRadiusM);  // warm-up
  Percentiles p;
  std::size_t merged = 0, calls = 0;
  for (auto _ : state) {
    p.Time([&] {
      const auto view = engine.GetMergedView(ego, kRadiusM);
      if (view.ok()) merged += view->vehicles.size(), ++calls;
      benchmark::DoNotOptimize(view);
    });
  }
  const bool still_feeding = feeding;
  if (feeder.joinable()) feeder.join();
  p.Report(state);
  state.counters["vehicles_merged"] = calls ? static_cast<double>(merged) / static_cast<double>(calls) : 0.0;
  state.counters["fed_throughout"] = streaming && still_feeding ? 1.0 : 0.0;
}
BENCHMARK(BM_EngineGetMergedView)->Arg(0)->Arg(1)->Iterations(300)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace fleetslam

BENCHMARK_MAIN();
