// Google Benchmark of the radar front end (detections/s through filtering + ego-velocity + clustering) and of
// the CTRA EKF (updates/s). Synthetic cycles need nothing; the nuScenes cycles read
// ../shared/data/nuscenes-radar/scene-0523 when run from the repo root and are skipped otherwise.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "core/common/time.h"
#include "core/dataset/nuscenes_reader.h"
#include "core/ekf/ctra_ekf.h"
#include "core/radar/radar_frontend.h"
#include "core/radar/testing/simulated_radar.h"

namespace fleetslam {
namespace {

constexpr char kRealScene[] = "../shared/data/nuscenes-radar/scene-0523";

// One cycle of the five-radar rig: ~500 detections (~100 per radar), 15 % of them on four moving cars.
struct SyntheticCycle {
  SensorRig rig = testing::NuScenesLikeRig();
  std::vector<RadarScan> scans;
  std::vector<StampedRadarScan> stamped;

  explicit SyntheticCycle(int static_points) {
    std::mt19937 rng(7);
    EgoVelocity ego;
    ego.velocity_vehicle_mps = Eigen::Vector2d(12.0, 0.0);
    ego.yaw_rate_radps = 0.05;
    std::vector<testing::SimTarget> targets = testing::RandomStaticPoints(static_points, &rng);
    for (int car = 0; car < 4; ++car) {
      const Eigen::Vector2d center(15.0 + 10.0 * car, car % 2 ? 4.0 : -4.0);
      for (int k = 0; k < 20; ++k) {
        targets.push_back({center + Eigen::Vector2d(0.2 * k - 2.0, 0.05 * k), Eigen::Vector2d(car % 2 ? -10.0 : 8.0, 0.0)});
      }
    }
    scans = testing::Observe(rig, ego, targets, 0.1, &rng);
    for (size_t i = 0; i < scans.size(); ++i) stamped.push_back({SecondsToNanos(1.0) + 10'000'000 * static_cast<int64_t>(i), &scans[i]});
  }
  int64_t detections() const {
    int64_t n = 0;
    for (const RadarScan& s : scans) n += static_cast<int64_t>(s.detections.size());
    return n;
  }
};

void BM_FrontendSyntheticCycle(benchmark::State& state) {
  const SyntheticCycle cycle(static_cast<int>(state.range(0)));
  auto frontend = RadarFrontend::Create(cycle.rig, RadarFrontendOptions{});
  for (auto _ : state) {
    auto result = frontend->ProcessCycle(cycle.stamped);
    benchmark::DoNotOptimize(result);
  }
  state.counters["detections_per_cycle"] = static_cast<double>(cycle.detections());
  state.SetItemsProcessed(state.iterations() * cycle.detections());  // detections/s
}
BENCHMARK(BM_FrontendSyntheticCycle)->Arg(300)->Arg(900)->Unit(benchmark::kMicrosecond);

void BM_FilterOnly(benchmark::State& state) {
  const SyntheticCycle cycle(900);
  const DetectionFilterOptions options;
  for (auto _ : state) {
    for (size_t i = 0; i < cycle.scans.size(); ++i) {
      auto r = FilterScan(cycle.scans[i], cycle.rig.radars[i], options);
      benchmark::DoNotOptimize(r);
    }
  }
  state.SetItemsProcessed(state.iterations() * cycle.detections());
}
BENCHMARK(BM_FilterOnly)->Unit(benchmark::kMicrosecond);

void BM_EgoVelocityOnly(benchmark::State& state) {
  const SyntheticCycle cycle(900);
  std::vector<DopplerObservation> obs;
  for (size_t i = 0; i < cycle.scans.size(); ++i) {
    for (const RadarDetection& d : cycle.scans[i].detections) obs.push_back(MakeDopplerObservation(d, cycle.rig.radars[i], 0.1));
  }
  for (auto _ : state) {
    auto r = EstimateEgoVelocity(obs, EgoVelocityOptions{});
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(obs.size()));
}
BENCHMARK(BM_EgoVelocityOnly)->Unit(benchmark::kMicrosecond);

void BM_DbscanOnly(benchmark::State& state) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-60.0, 60.0);
  std::vector<Eigen::Vector2d> pts(static_cast<size_t>(state.range(0)));
  for (auto& p : pts) p = Eigen::Vector2d(u(rng), u(rng));
  for (auto _ : state) {
    auto r = Dbscan(pts, DbscanOptions{});
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_DbscanOnly)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

// All 40 sample cycles of scene-0523 (about 480 real ARS 408 detections each), one per iteration.
void BM_FrontendNuScenesCycles(benchmark::State& state) {
  if (!std::filesystem::exists(kRealScene)) {
    state.SkipWithError("../shared/data/nuscenes-radar/scene-0523 not found (run from the repo root)");
    return;
  }
  const StatusOr<NuScenesScene> scene = ReadNuScenesScene(kRealScene);
  if (!scene.ok()) {
    state.SkipWithError(scene.status().ToString().c_str());
    return;
  }
  const NuScenesSensorData& data = scene->sensor_data;
  std::vector<std::vector<StampedRadarScan>> cycles;
  int64_t detections = 0;
  for (const NuScenesSample& s : data.samples) {
    cycles.emplace_back();
    for (int i : s.sweep_indices) {
      cycles.back().push_back({data.sweeps[i].stamp_ns, &data.sweeps[i].scan});
      detections += static_cast<int64_t>(data.sweeps[i].scan.detections.size());
    }
  }
  auto frontend = RadarFrontend::Create(data.rig, RadarFrontendOptions{});
  size_t k = 0;
  for (auto _ : state) {
    auto result = frontend->ProcessCycle(cycles[k]);
    benchmark::DoNotOptimize(result);
    k = (k + 1) % cycles.size();
  }
  state.counters["detections_per_cycle"] = static_cast<double>(detections) / static_cast<double>(cycles.size());
  state.SetItemsProcessed(state.iterations() * detections / static_cast<int64_t>(cycles.size()));
}
BENCHMARK(BM_FrontendNuScenesCycles)->Unit(benchmark::kMicrosecond);

// EKF: IMU at 100 Hz interleaved with wheel speed at 50 Hz, applied in order; one update per iteration.
void BM_EkfInOrderUpdates(benchmark::State& state) {
  auto ekf = CtraEkf::Create(CtraEkfOptions{});
  int64_t k = 0;
  Imu imu;
  imu.angular_velocity_radps.z() = 0.05;
  for (auto _ : state) {
    const int64_t t = 10'000'000 * k;
    auto r = (k % 3 == 2) ? ekf->AddWheelSpeed(t, WheelSpeed{10.0}) : ekf->AddImu(t, imu);
    benchmark::DoNotOptimize(r);
    ++k;
  }
  state.SetItemsProcessed(state.iterations());  // updates/s
}
BENCHMARK(BM_EkfInOrderUpdates);

// A wheel speed arriving `range(0)` ms late among 100 Hz IMU messages: insertion and re-filtering.
void BM_EkfLateUpdate(benchmark::State& state) {
  auto ekf = CtraEkf::Create(CtraEkfOptions{});
  Imu imu;
  int64_t k = 0;
  const int64_t late_ns = state.range(0) * 1'000'000;
  for (; k < 200; ++k) (void)ekf->AddImu(10'000'000 * k, imu);
  for (auto _ : state) {
    (void)ekf->AddImu(10'000'000 * k, imu);
    auto r = ekf->AddWheelSpeed(10'000'000 * k - late_ns + 1, WheelSpeed{10.0});
    benchmark::DoNotOptimize(r);
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EkfLateUpdate)->Arg(50)->Arg(200);

void BM_EkfRelativeMotion(benchmark::State& state) {
  auto ekf = CtraEkf::Create(CtraEkfOptions{});
  Imu imu;
  int64_t k = 0;
  for (; k < 1000; ++k) (void)ekf->AddImu(10'000'000 * k, imu);
  const int64_t t1 = 10'000'000 * (k - 1), t0 = t1 - state.range(0) * 1'000'000;
  for (auto _ : state) {
    auto r = ekf->RelativeMotion(t0, t1);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_EkfRelativeMotion)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace fleetslam

BENCHMARK_MAIN();
