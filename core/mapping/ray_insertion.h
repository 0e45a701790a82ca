// Inserting range detections into a ProbabilityGrid by ray tracing (seed 003 section 4.2), with the sensor
// model of section 4.2.1 that keeps only the range uncertainty: cells the ray crossed well before the
// detection get the "free" probability, cells within two standard deviations of the detected range get
// 0.5 + (p_hit - 0.5) * exp(-(r - r_det)^2 / (2 sigma_r^2)).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mapping/probability_grid.h"

namespace fleetslam {

struct RayInsertionOptions {
  double p_hit = 0.70;            // peak occupancy probability at the detected range
  double p_free = 0.45;           // probability for cells the ray passed through
  double min_range_sigma_m = 0.2; // floor on sigma_r (sensor rms below the cell size is not resolvable)
  double max_free_ray_m = 80.0;   // free space is traced at most this far back from the detection
  // A ray stops clearing at the first cell already occupied with at least this probability, before its own
  // hit: what lies behind a confidently occupied cell (a wall) is not seen to be free by a detection beyond
  // it (multipath, a ghost, a return through glass or a gap too narrow for the grid). Those rays hatched the
  // inside of buildings with free space. The detection's own hit is still inserted. 0 = no limit.
  double stop_free_at_probability = 0.0;

  bool IsValid(std::string* error) const;
};

// One detection to insert: where the ray starts (the sensor) and where it ended. A Ray has no frame of its
// own: the container that holds it names it (`rays_world`, `rays_node`, `rays_continuous`, `pending_rays_odom_`;
// docs/frames.md lists the engine's frames), and a grid takes rays in its own frame.
struct Ray {
  Eigen::Vector2d origin_m;
  Eigen::Vector2d hit_m;
  double range_sigma_m = 0.0;  // 1-sigma range uncertainty
};

// Walks one ray through the sensor model above: calls visit(cell, log_odds_update) once for each distinct cell
// the ray touches, from the free end (at most max_free_ray_m before the detection) to two sigma beyond it.
// `cell_of` maps a world point to its cell; any grid with the CellIndex convention of ProbabilityGrid works.
// `occupied_log_odds(cell)` gives a cell's present log-odds (for stop_free_at_probability).
template <typename CellOf, typename Visit, typename OccupiedLogOdds>
void TraceRay(const Ray& ray, const RayInsertionOptions& options, double resolution_m, const CellOf& cell_of,
              const Visit& visit, const OccupiedLogOdds& occupied_log_odds) {
  const Eigen::Vector2d delta = ray.hit_m - ray.origin_m;
  const double range_m = delta.norm();
  if (!(range_m > 1e-6)) return;
  const Eigen::Vector2d dir = delta / range_m;
  const double sigma = std::max(ray.range_sigma_m, options.min_range_sigma_m);
  const double start_m = std::max(0.0, range_m - options.max_free_ray_m);
  const double end_m = range_m + 2.0 * sigma;
  const float free_log_odds = ProbabilityToLogOdds(options.p_free);
  const bool stop_at_occupied = options.stop_free_at_probability > 0.0;
  const float stop_log_odds = stop_at_occupied ? ProbabilityToLogOdds(options.stop_free_at_probability) : 0.0f;
  bool blocked = false;
  // Half-cell steps; each distinct cell takes the model value at the first sample that entered it.
  CellIndex last{INT64_MIN, INT64_MIN};
  const double step = 0.5 * resolution_m;
  for (double r = start_m; r <= end_m; r += step) {
    const CellIndex cell = cell_of(Eigen::Vector2d(ray.origin_m + r * dir));
    if (cell == last) continue;
    last = cell;
    const double d = r - range_m;
    if (d < -2.0 * sigma) {
      if (blocked) continue;
      if (stop_at_occupied && occupied_log_odds(cell) >= stop_log_odds) {
        blocked = true;
        continue;
      }
      visit(cell, free_log_odds);
    } else {
      const double p = 0.5 + (options.p_hit - 0.5) * std::exp(-d * d / (2.0 * sigma * sigma));
      visit(cell, ProbabilityToLogOdds(p));
    }
  }
}

// TraceRay without a grid to look at: stop_free_at_probability does not apply.
template <typename CellOf, typename Visit>
void TraceRay(const Ray& ray, const RayInsertionOptions& options, double resolution_m, const CellOf& cell_of,
              const Visit& visit) {
  TraceRay(ray, options, resolution_m, cell_of, visit, [](const CellIndex&) { return 0.0f; });
}

// Applies every ray; returns the bounding box of the touched cells (nullopt when nothing was touched).
std::optional<CellBounds> InsertRays(const std::vector<Ray>& rays, const RayInsertionOptions& options,
                                     ProbabilityGrid* grid);

}  // namespace fleetslam
