// The Doppler evaluation of nuScenes scene-0523 (docs/radar-frontend.md) under the choices the issue leaves open:
// one cycle per radar scan, the box margin, a fixed static threshold, the false-alarm code limit and the ground
// truth's window. Each variant is one whole evaluation; its figures are counters, printed and never asserted
// (core/dataset/doppler_eval_test.cc asserts the recorded default and per-radar figures). Reads
// ../shared/data/nuscenes-radar/scene-0523 when run from the repo root and is skipped otherwise.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>
#include <string>

#include "core/dataset/doppler_eval.h"
#include "core/dataset/nuscenes_reader.h"

namespace fleetslam {
namespace {

constexpr char kRealScene[] = "../shared/data/nuscenes-radar/scene-0523";

void BM_DopplerEvalScene0523(benchmark::State& state, const DopplerEvalOptions& options) {
  if (!std::filesystem::exists(kRealScene)) {
    state.SkipWithError("../shared/data/nuscenes-radar/scene-0523 not found (run from the repo root)");
    return;
  }
  static const StatusOr<NuScenesScene> scene = ReadNuScenesScene(kRealScene);  // read once for every variant
  if (!scene.ok()) {
    state.SkipWithError(scene.status().ToString().c_str());
    return;
  }
  std::optional<StatusOr<DopplerEvalReport>> report;
  for (auto _ : state) report.emplace(EvaluateDoppler(*scene, options));
  if (!report->ok()) {
    state.SkipWithError(report->status().ToString().c_str());
    return;
  }
  const DopplerEvalReport& r = **report;
  state.counters["valid_cycles"] = r.valid_cycle_fraction;
  state.counters["speed_rmse_mps"] = r.speed_rmse_mps;
  state.counters["yaw_rate_rmse_dps"] = r.yaw_rate_rmse_dps;
  state.counters["clustered_P"] = r.clustered_labels.precision();
  state.counters["clustered_R"] = r.clustered_labels.recall();
  state.counters["doppler_P"] = r.doppler_labels.precision();
  state.counters["doppler_R"] = r.doppler_labels.recall();
}

// Each variant: its name and how it changes the default options.
struct Variant {
  const char* name;
  void (*change)(DopplerEvalOptions*);
};
constexpr Variant kVariants[] = {
    {"default", [](DopplerEvalOptions*) {}},
    {"per_radar_scan", [](DopplerEvalOptions* o) { o->cycle_mode = DopplerCycleMode::kPerRadarScan; }},
    {"box_margin_1m", [](DopplerEvalOptions* o) { o->box_margin_m = 1.0; }},
    {"fixed_0.3mps_threshold", [](DopplerEvalOptions* o) { o->frontend.ego_velocity.static_threshold_sigmas = 0.0; }},
    // The false-alarm code limit: pdh0 <= 2 is a false-alarm probability of at most 50 %.
    {"pdh0_max_50pct", [](DopplerEvalOptions* o) { o->frontend.filter.ars408_max_pdh0 = 2; }},
    {"gt_window_0.1s", [](DopplerEvalOptions* o) { o->gt_half_window_s = 0.1; }},
};

}  // namespace
}  // namespace fleetslam

int main(int argc, char** argv) {
  for (const fleetslam::Variant& v : fleetslam::kVariants) {
    fleetslam::DopplerEvalOptions options;
    v.change(&options);
    benchmark::RegisterBenchmark((std::string("BM_DopplerEvalScene0523/") + v.name).c_str(),
                                 fleetslam::BM_DopplerEvalScene0523, options)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
