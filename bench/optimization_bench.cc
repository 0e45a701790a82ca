// Benchmarks of the pose-graph back end: the cost of one incremental optimisation as the graph grows.
// The requirement: it must not grow with the number of scans faster than the graph does (O(n) per
// step here, reported by Google Benchmark's complexity fit), and a window bounds it.
#include <benchmark/benchmark.h>

#include <random>

#include "core/optimization/pose_graph_2d.h"

namespace fleetslam {
namespace {

// A robot circling a 16 m square, one node per metre, odometry with noise and a loop closure to the node
// one lap earlier (a ladder graph: loop closures everywhere, bounded fill-in, like a vehicle on a route).
class GrowingGraph {
 public:
  explicit GrowingGraph(const PoseGraphSolverOptions& options) : graph_(PoseGraph2d::Create(options).value()) {}

  void AddNode() {
    const int k = next_id_++;
    const bool corner = (k % 4) == 3;
    const Rigid2d step({1.0, 0.0}, corner ? kPi / 2 : 0.0);
    const Rigid2d noisy(step.translation() + 0.02 * Eigen::Vector2d(n_(rng_), n_(rng_)),
                        step.yaw_rad() + 0.01 * n_(rng_));
    if (k == 0) {
      (void)graph_->AddNode(0, Rigid2d());
      return;
    }
    (void)graph_->AddNode(k, graph_->Pose(k - 1).value() * noisy);
    (void)graph_->AddRelativePose(RelativePoseKind::kOdometry, k - 1, k, noisy, information_);
    if (k >= kPerLap) {
      (void)graph_->AddRelativePose(RelativePoseKind::kLoopClosure, k - kPerLap, k, Rigid2d(), information_);
    }
  }
  PoseGraph2d& graph() { return *graph_; }

 private:
  static constexpr int kPerLap = 16;
  std::unique_ptr<PoseGraph2d> graph_;
  int next_id_ = 0;
  std::mt19937 rng_{1};
  std::normal_distribution<double> n_{0.0, 1.0};
  const Eigen::Matrix3d information_ = Eigen::Vector3d(2500.0, 2500.0, 10000.0).asDiagonal();
};

void IncrementalStep(benchmark::State& state, int window_nodes) {
  PoseGraphSolverOptions options;
  options.incremental_window_nodes = window_nodes;
  GrowingGraph g(options);
  for (int64_t k = 0; k < state.range(0); ++k) g.AddNode();
  (void)g.graph().OptimizeFull();
  for (auto _ : state) {
    g.AddNode();  // one new scan: a node, its odometry and a loop closure
    benchmark::DoNotOptimize(g.graph().OptimizeIncremental());
  }
  state.SetComplexityN(state.range(0));
  state.counters["nodes"] = static_cast<double>(g.graph().num_nodes());
}

void BM_IncrementalStep(benchmark::State& state) { IncrementalStep(state, 0); }
void BM_IncrementalStepWindow200(benchmark::State& state) { IncrementalStep(state, 200); }

BENCHMARK(BM_IncrementalStep)
    ->RangeMultiplier(2)
    ->Range(1000, 16000)
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);
BENCHMARK(BM_IncrementalStepWindow200)
    ->RangeMultiplier(2)
    ->Range(1000, 16000)
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::o1);

}  // namespace
}  // namespace fleetslam

BENCHMARK_MAIN();
