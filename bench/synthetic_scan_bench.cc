// The synthetic 2D scan's cost per cloud (core/pointcloud/synthetic_scan.h): the simulator's tilted-down
// lidar on demo-loop's first car (lidar=1, 271 beams at 25 Hz, 20 s), each cloud added at its true pose, the
// scan taken each time the window has been renewed (as the trajectory builder does). Arg: window_scans (w).
// Figures: docs/synthetic-scans.md.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "core/pointcloud/synthetic_scan.h"
#include "tools/sim/simulator.h"

namespace fleetslam {
namespace {

struct Cloud {
  Eigen::Isometry3d T_odom_vehicle;
  std::vector<Eigen::Vector3f> points_vehicle_m;
};

std::vector<Cloud> DemoLoopClouds(SyntheticScanOptions* options) {
  auto scenario = sim::MakeScenario("demo-loop:lidar=1");
  scenario->duration_s = 20.0;
  const VehicleDescription& car = scenario->vehicles[0].vehicle;
  const PointCloudMount& mount = car.rig.point_clouds[0];
  *options = *mount.synthetic_scan;
  const sim::SimOutput drive = sim::Simulate(*scenario, 1);
  const std::vector<StampedPose2d>& truth = drive.truth.at(car.vehicle_id);
  std::vector<Cloud> clouds;
  for (const auto& r : drive.records) {
    const auto* c = std::get_if<PointCloud>(&r.message.payload);
    if (c == nullptr || r.vehicle_id != car.vehicle_id) continue;
    const auto it = std::lower_bound(truth.begin(), truth.end(), r.message.stamp_ns,
                                     [](const StampedPose2d& p, int64_t t) { return p.stamp_ns < t; });
    const Rigid2d& T = (it == truth.end() ? truth.back() : *it).T_world_vehicle;
    Cloud cloud;
    cloud.T_odom_vehicle = Eigen::Isometry3d::Identity();
    cloud.T_odom_vehicle.translation() << T.translation(), 0.0;
    cloud.T_odom_vehicle.rotate(Eigen::AngleAxisd(T.yaw_rad(), Eigen::Vector3d::UnitZ()));
    for (const Eigen::Vector3f& p : c->points_m) cloud.points_vehicle_m.push_back(mount.T_vehicle_sensor.cast<float>() * p);
    clouds.push_back(std::move(cloud));
  }
  return clouds;
}

void BM_SyntheticScanPerCloud(benchmark::State& state) {
  SyntheticScanOptions options;
  const std::vector<Cloud> clouds = DemoLoopClouds(&options);
  options.window_scans = static_cast<int>(state.range(0));
  std::size_t points_out = 0;
  for (auto _ : state) {
    auto scanner = SyntheticScanner::Create(options);
    int inserted = 0;
    for (const Cloud& c : clouds) {
      if (!scanner->AddCloud(0, c.T_odom_vehicle, c.points_vehicle_m)) continue;
      if (++inserted < options.window_scans) continue;
      inserted = 0;
      points_out += scanner->Scan(c.T_odom_vehicle).size();
    }
    benchmark::DoNotOptimize(points_out);
  }
  state.counters["clouds"] = static_cast<double>(clouds.size());
  // Seconds per cloud (printed with an SI prefix: 2.1m = 2.1 ms).
  state.counters["s_per_cloud"] = benchmark::Counter(static_cast<double>(clouds.size() * state.iterations()),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SyntheticScanPerCloud)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace fleetslam

BENCHMARK_MAIN();
