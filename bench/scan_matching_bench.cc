// Benchmarks of the scan matchers (core/scan_matching): milliseconds per match on the synthetic room of the
// tests (40 m x 24 m, 0.1 m cells), scans of 100 and 1000 points within 30 m, guess off by the window's scale.
// Results and how to reproduce them: docs/scan-matching.md.
#include <benchmark/benchmark.h>

#include <random>

#include "core/scan_matching/ceres_scan_matcher.h"
#include "core/scan_matching/correlative_scan_matcher.h"
#include "core/scan_matching/fast_correlative_scan_matcher.h"
#include "core/scan_matching/testing/synthetic_world.h"

namespace fleetslam {
namespace {

constexpr double kDeg = kPi / 180.0;

struct Fixture {
  Fixture()
      : world(testing::RoomWorld()),
        probability_grid(testing::BuildGrid(world, 0.1)),
        grid(testing::MatchGridOf(probability_grid)),
        smoothed(testing::MatchGridOf(probability_grid, 0.2)) {}
  testing::SyntheticWorld world;
  ProbabilityGrid probability_grid;
  ScanMatchGrid grid;
  ScanMatchGrid smoothed;
  const Rigid2d T_true{Eigen::Vector2d(14.0, 11.0), 1.0};

  ScanPointCloud Scan(int points) const {
    std::mt19937 rng(static_cast<unsigned>(points));
    return testing::SampleScan(world, T_true, points, 30.0, {0.05, 0.1}, &rng);
  }
};

const Fixture& TheFixture() {
  static const Fixture* fixture = new Fixture();
  return *fixture;
}

// Window 0: 1 m / 5 deg (local matching), guess off by (0.6, -0.4) m, 3 deg.
// Window 1: 7 m / 30 deg (loop closure), guess off by (4.5, -3) m, 20 deg.
Rigid2d Guess(const Rigid2d& T_true, int window) {
  return window == 0 ? Rigid2d(T_true.translation() + Eigen::Vector2d(0.6, -0.4), T_true.yaw_rad() + 3.0 * kDeg)
                     : Rigid2d(T_true.translation() + Eigen::Vector2d(4.5, -3.0), T_true.yaw_rad() - 20.0 * kDeg);
}

void SetWindow(int window, double* linear_m, double* angular_rad) {
  *linear_m = window == 0 ? 1.0 : 7.0;
  *angular_rad = (window == 0 ? 5.0 : 30.0) * kDeg;
}

void BM_Correlative(benchmark::State& state) {
  const Fixture& f = TheFixture();
  const int points = static_cast<int>(state.range(0));
  const int window = static_cast<int>(state.range(1));
  CorrelativeScanMatcherOptions o;
  SetWindow(window, &o.linear_search_window_m, &o.angular_search_window_rad);
  const auto matcher = CorrelativeScanMatcher::Create(f.grid, o).value();
  const ScanPointCloud scan = f.Scan(points);
  const Rigid2d guess = Guess(f.T_true, window);
  int64_t candidates = 0;
  for (auto _ : state) {
    auto match = matcher->Match(scan, guess);
    candidates = match->candidates_scored;
    benchmark::DoNotOptimize(match);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
}

void BM_CorrelativeExhaustive(benchmark::State& state) {
  const Fixture& f = TheFixture();
  CorrelativeScanMatcherOptions o;
  const auto matcher = CorrelativeScanMatcher::Create(f.grid, o).value();
  const ScanPointCloud scan = f.Scan(static_cast<int>(state.range(0)));
  const Rigid2d guess = Guess(f.T_true, 0);
  for (auto _ : state) benchmark::DoNotOptimize(matcher->MatchExhaustive(scan, guess));
}

void BM_BranchAndBound(benchmark::State& state) {
  const Fixture& f = TheFixture();
  const int window = static_cast<int>(state.range(1));
  FastCorrelativeScanMatcherOptions o;
  SetWindow(window, &o.linear_search_window_m, &o.angular_search_window_rad);
  const auto matcher = FastCorrelativeScanMatcher::Create(f.grid, o).value();
  const ScanPointCloud scan = f.Scan(static_cast<int>(state.range(0)));
  const Rigid2d guess = Guess(f.T_true, window);
  int64_t nodes = 0;
  for (auto _ : state) {
    auto match = matcher->Match(scan, guess);
    nodes = match->has_value() ? (*match)->nodes_scored : -1;
    benchmark::DoNotOptimize(match);
  }
  state.counters["nodes"] = static_cast<double>(nodes);
}

void BM_Ceres(benchmark::State& state) {
  const Fixture& f = TheFixture();
  const auto matcher = CeresScanMatcher::Create(CeresScanMatcherOptions{}).value();
  const ScanPointCloud scan = f.Scan(static_cast<int>(state.range(0)));
  // The error the correlative matcher leaves, times three.
  const Rigid2d guess(f.T_true.translation() + Eigen::Vector2d(0.25, -0.2), f.T_true.yaw_rad() + 1.5 * kDeg);
  int iterations = 0;
  for (auto _ : state) {
    auto match = matcher->Match(f.smoothed, scan, guess);
    iterations = match->iterations;
    benchmark::DoNotOptimize(match);
  }
  state.counters["ceres_iterations"] = iterations;
}

// Once per grid (submap): extraction from the tiled grid, and each matcher's precomputation.
void BM_BuildScanMatchGrid(benchmark::State& state) {
  const Fixture& f = TheFixture();
  ScanMatchGridOptions o;
  o.smoothing_sigma_m = static_cast<double>(state.range(0)) / 10.0;
  for (auto _ : state) benchmark::DoNotOptimize(ScanMatchGrid::FromProbabilityGrid(f.probability_grid, std::nullopt, o));
}

void BM_PrecomputeCorrelative(benchmark::State& state) {
  const Fixture& f = TheFixture();
  for (auto _ : state) benchmark::DoNotOptimize(CorrelativeScanMatcher::Create(f.grid, CorrelativeScanMatcherOptions{}));
}

void BM_PrecomputeBranchAndBound(benchmark::State& state) {
  const Fixture& f = TheFixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(FastCorrelativeScanMatcher::Create(f.grid, FastCorrelativeScanMatcherOptions{}));
  }
}

BENCHMARK(BM_Correlative)->ArgsProduct({{100, 1000}, {0, 1}})->ArgNames({"points", "window"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CorrelativeExhaustive)->Arg(100)->Arg(1000)->ArgName("points")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BranchAndBound)->ArgsProduct({{100, 1000}, {0, 1}})->ArgNames({"points", "window"})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ceres)->Arg(100)->Arg(1000)->ArgName("points")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildScanMatchGrid)->Arg(0)->Arg(2)->ArgName("sigma_dm")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PrecomputeCorrelative)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PrecomputeBranchAndBound)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fleetslam

BENCHMARK_MAIN();
