// Benchmarks of the road-boundary path: one live-grid update (forgetting over the whole window + one radar
// cycle of rays) and one boundary frame (edge map, RANSAC per segment and side, evidence, tracking) on a
// straight road with guardrails on both sides and random clutter, seen from a vehicle driving at 25 m/s.
#include <benchmark/benchmark.h>

#include <random>

#include "core/boundaries/road_boundary_tracker.h"
#include "core/mapping/live_grid.h"

namespace fleetslam {
namespace {

constexpr int64_t kCycleNs = 70'000'000;  // ~14 Hz radar cycles

// The rays of cycle k: guardrail posts every 2 m at +4 m and -9 m within 60 m, 30 clutter points.
std::vector<Ray> CycleRays(int k, std::mt19937* rng) {
  const double x = 25.0 * 0.07 * k;
  std::uniform_real_distribution<double> ux(-40.0, 60.0), uy(-20.0, 20.0);
  std::vector<Ray> rays;
  for (double p = std::floor((x - 40.0) / 2.0) * 2.0; p <= x + 60.0; p += 2.0) {
    rays.push_back({{x, 0.0}, {p, 4.0}, 0.2});
    rays.push_back({{x, 0.0}, {p, -9.0}, 0.2});
  }
  for (int i = 0; i < 30; ++i) rays.push_back({{x, 0.0}, {x + ux(*rng), uy(*rng)}, 0.2});
  return rays;
}

void BM_LiveGridUpdate(benchmark::State& state) {
  LiveGrid grid(LiveGridOptions{});
  std::mt19937 rng(1);
  int k = 0;
  std::size_t rays = 0;
  for (auto _ : state) {
    const auto r = CycleRays(k, &rng);
    rays += r.size();
    grid.Update((k + 1) * kCycleNs, {25.0 * 0.07 * k, 0.0}, r);
    ++k;
  }
  state.counters["detections/s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LiveGridUpdate)->Unit(benchmark::kMicrosecond);

void BM_BoundaryFrame(benchmark::State& state) {
  LiveGrid grid(LiveGridOptions{});
  RoadBoundaryOptions options;
  options.frame_interval_s = 0.0;  // a frame at every node
  RoadBoundaryTracker tracker(options);
  std::mt19937 rng(2);
  int k = 0;
  const auto step = [&] {
    grid.Update((k + 1) * kCycleNs, {25.0 * 0.07 * k, 0.0}, CycleRays(k, &rng));
    ++k;
  };
  for (int i = 0; i < 40; ++i) {  // fill the grid and start the tracks
    step();
    tracker.AddNode({k * kCycleNs, Rigid2d({25.0 * 0.07 * (k - 1), 0.0}, 0.0)}, grid);
  }
  for (auto _ : state) {
    state.PauseTiming();
    step();
    state.ResumeTiming();
    benchmark::DoNotOptimize(tracker.AddNode({k * kCycleNs, Rigid2d({25.0 * 0.07 * (k - 1), 0.0}, 0.0)}, grid));
  }
}
BENCHMARK(BM_BoundaryFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fleetslam

BENCHMARK_MAIN();
