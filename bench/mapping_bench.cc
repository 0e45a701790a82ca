// Benchmarks of the mapping kernels: ray insertion into the log-odds grid, and rasterising a map region.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "core/mapping/grid_raster.h"
#include "core/mapping/ray_insertion.h"

namespace fleetslam {
namespace {

std::vector<Ray> RandomRays(int n, double max_range_m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159), range(1.0, max_range_m);
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i) {
    const double a = angle(rng), r = range(rng);
    rays.push_back({{0.0, 0.0}, {r * std::cos(a), r * std::sin(a)}, 0.25});
  }
  return rays;
}

// One radar cycle of 64 detections at up to `range` metres, inserted repeatedly into the same area.
void BM_InsertRays(benchmark::State& state) {
  ProbabilityGrid grid(ProbabilityGridOptions{});
  const auto rays = RandomRays(64, static_cast<double>(state.range(0)), 1);
  for (auto _ : state) benchmark::DoNotOptimize(InsertRays(rays, RayInsertionOptions{}, &grid));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rays.size()));
  state.counters["detections/s"] = benchmark::Counter(static_cast<double>(state.iterations() * rays.size()),
                                                      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InsertRays)->Arg(20)->Arg(60)->Arg(120);

void BM_Rasterize200m(benchmark::State& state) {
  ProbabilityGrid grid(ProbabilityGridOptions{});
  InsertRays(RandomRays(20000, 100.0, 2), RayInsertionOptions{}, &grid);
  const double res = 0.2 * static_cast<double>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(Rasterize(grid, WorldRegion{-100, -100, 100, 100}, res, RasterLimits{}));
  }
}
BENCHMARK(BM_Rasterize200m)->Arg(1)->Arg(5);

}  // namespace
}  // namespace fleetslam

BENCHMARK_MAIN();
