// Benchmarks of the mapping kernels: ray insertion into the log-odds grid, rasterising a map region, and
// casting a point cloud into the 3D OctoMap.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "core/mapping/grid_raster.h"
#include "core/mapping/octo_map_3d.h"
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

// A lidar-like cloud: azimuth all round, elevation -15..+15 deg, range uniform in [2, max_range_m], seen
// from 1.8 m above the origin (world frame).
std::vector<Eigen::Vector3d> RandomCloud(int n, double max_range_m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> azimuth(-3.14159, 3.14159), elevation(-0.26, 0.26), range(2.0, max_range_m);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) {
    const double a = azimuth(rng), e = elevation(rng), r = range(rng);
    points.emplace_back(r * std::cos(e) * std::cos(a), r * std::cos(e) * std::sin(a), 1.8 + r * std::sin(e));
  }
  return points;
}

// One 10,000-point cloud at 0.2 m voxels (engine.octomap defaults), cast repeatedly into the same map (the
// steady state of a vehicle re-observing its surroundings). Arg: the longest range, metres.
void BM_OctoMapInsertCloud10k(benchmark::State& state) {
  OctoMap3d map(OctoMap3dOptions{});
  const auto points = RandomCloud(10000, static_cast<double>(state.range(0)), 3);
  const Eigen::Vector3d origin_world_m(0.0, 0.0, 1.8);
  for (auto _ : state) benchmark::DoNotOptimize(map.InsertPointCloud(origin_world_m, points));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points.size()));
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(state.iterations() * points.size()),
                                                  benchmark::Counter::kIsRate);
  state.counters["nodes"] = static_cast<double>(map.node_count());
  state.counters["MB"] = static_cast<double>(map.MemoryBytes()) / 1e6;
}
BENCHMARK(BM_OctoMapInsertCloud10k)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fleetslam

BENCHMARK_MAIN();
