// `fleetslam optimize-g2o FILE`: the service's pose-graph optimiser on a g2o / TORO / iSAM benchmark file.
#include <cstdio>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "core/optimization/g2o_benchmark.h"

namespace fleetslam::cli {

int OptimizeG2o(const Global& g, const OptimizeOptions& o) {
  G2oBenchmarkOptions options;
  if (o.init == "chordal") options.initialization = G2oBenchmarkOptions::Initialization::kChordal;
  else if (o.init == "file") options.initialization = G2oBenchmarkOptions::Initialization::kFile;
  else options.initialization = G2oBenchmarkOptions::Initialization::kOdometry;
  options.objective = o.objective == "chi2" ? G2oBenchmarkOptions::Objective::kChi2 : G2oBenchmarkOptions::Objective::kSeSync;
  options.max_iterations = o.max_iterations;
  options.num_threads = o.threads;
  options.ground_truth_path = o.ground_truth;
  const auto r = RunG2oBenchmark(o.file, options);
  if (!r.ok()) return Fail("optimize-g2o " + o.file, r.status());
  if (!o.out.empty()) {
    if (const auto s = WriteG2oFile(o.out, r->optimized); !s.ok()) return Fail("optimize-g2o", s);
  }
  nlohmann::json j = {{"file", r->path}, {"dimension", r->dimension}, {"poses", r->poses}, {"edges", r->edges},
                      {"initialization", r->initialization}, {"objective", o.objective},
                      {"chi2_initial", r->chi2_initial}, {"chi2", r->chi2_final},
                      {"sesync_objective_initial", r->sesync_objective_initial},
                      {"sesync_objective", r->sesync_objective}, {"iterations", r->iterations},
                      {"converged", r->converged}, {"load_s", r->load_s}, {"initialization_s", r->initialization_s},
                      {"solve_s", r->solve_s}, {"wall_s", r->wall_s}, {"solver_summary", r->solver_summary}};
  if (r->ate) {
    j["ate_rmse_m"] = r->ate->rmse_m;
    j["ate_max_m"] = r->ate->max_m;
    j["ate_matched_poses"] = r->ate->matched_poses;
  }
  if (g.json) {
    PrintJson(j);
  } else {
    std::printf("%s: %zu poses, %zu edges (%dD), %s start: chi2 %.6g -> %.6g, SE-Sync objective %.6g, %d iterations, "
                "%.3f s\n", r->path.c_str(), r->poses, r->edges, r->dimension, r->initialization.c_str(),
                r->chi2_initial, r->chi2_final, r->sesync_objective, r->iterations, r->wall_s);
    if (r->ate) std::printf("  ATE %.4f m (max %.4f) against %s\n", r->ate->rmse_m, r->ate->max_m, o.ground_truth.c_str());
  }
  return 0;
}

}  // namespace fleetslam::cli
