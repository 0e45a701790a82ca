// End-to-end engine throughput without the network: the simulator's demo drive (two cars, five radars
// each) accepted and processed by a FleetEngine, reported as scans/s and real-time factor.
#include <benchmark/benchmark.h>

#include "core/engine/fleet_engine.h"
#include "tools/sim/simulator.h"

namespace fleetslam {
namespace {

void BM_EngineDemoLoop(benchmark::State& state) {
  auto scenario = sim::MakeScenario("demo-loop");
  scenario->duration_s = 20.0;
  const sim::SimOutput drive = sim::Simulate(*scenario, 1);
  uint64_t scans = 0;
  for (const auto& r : drive.records) scans += std::holds_alternative<RadarScan>(r.message.payload) ? 1 : 0;
  for (auto _ : state) {
    EngineOptions options;
    options.worker_threads = static_cast<int>(state.range(0));
    FleetEngine engine(options);
    for (const auto& v : scenario->vehicles) (void)engine.RegisterVehicle(v.vehicle, std::nullopt);
    for (const auto& r : drive.records) (void)engine.Accept(r.vehicle_id, r.message);
    for (const auto& v : scenario->vehicles) (void)engine.WaitProcessed(v.vehicle.vehicle_id, std::chrono::minutes(5));
  }
  state.counters["scans/s"] = benchmark::Counter(static_cast<double>(scans * state.iterations()), benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] =
      benchmark::Counter(scenario->duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EngineDemoLoop)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace fleetslam

BENCHMARK_MAIN();
