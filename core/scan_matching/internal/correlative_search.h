// Shared machinery of the correlative matchers (correlative_scan_matcher.h, fast_correlative_scan_matcher.h):
// the discretised search space, max-pooled grids, candidate scoring and the reference exhaustive search.
//
// A candidate is (a, dx, dy): yaw = initial yaw + a * angular_step, translation = initial translation +
// (dx, dy) * resolution. Its score is the weighted mean grid value of the cells its points fall in. Every
// search scores candidates with the same function and orders equal scores with the same tie-break, so an
// exact search (two-level, branch and bound) returns bit for bit the candidate the exhaustive search returns.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/scan_matching/scan_match_grid.h"
#include "core/scan_matching/scan_point_cloud.h"
#include "core/transform/rigid2.h"

namespace fleetslam {
namespace scan_matching_internal {

// The max over the window [ix, ix + w) x [iy, iy + w) of a ScanMatchGrid's cells (w = window_cells), for every
// window that overlaps the grid; cells beyond the grid are unknown. Windows are indexed by their lower-left
// cell in the source grid's indices. w = 1 is the grid itself. Computed per row, then per column, with the
// van Herk / Gil-Werman running max (O(1) per cell for any w).
class MaxPoolGrid {
 public:
  MaxPoolGrid(const ScanMatchGrid& grid, int window_cells);
  // The grid of twice `finer`'s window: the max of finer's four windows (ix, iy) + {0, w}^2. Needs no
  // temporaries, so the branch-and-bound stack is built level by level from the grid itself.
  static MaxPoolGrid Doubled(const MaxPoolGrid& finer);

  // Applies a monotone non-decreasing f to every value (and to "unknown"); a monotone f commutes with the max,
  // so MapValues(log) of a window-1 grid is the log-likelihood grid.
  void MapValues(const std::function<float(float)>& f);

  int window_cells() const { return window_cells_; }
  float Value(int ix, int iy) const {
    const int x = ix + offset_;
    const int y = iy + offset_;
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return unknown_;
    return values_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)];
  }
  std::size_t MemoryBytes() const { return values_.size() * sizeof(float); }

 private:
  MaxPoolGrid() = default;

  int window_cells_;
  int offset_;  // window_cells - 1: storage index of window (ix, iy) is (ix + offset, iy + offset)
  int width_;
  int height_;
  float unknown_;
  std::vector<float> values_;
};

struct SearchSpace {
  double resolution_m = 0.0;
  double angular_step_rad = 0.0;
  int angle_steps = 0;   // a in [-angle_steps, angle_steps]
  int linear_cells = 0;  // dx, dy in [-linear_cells, linear_cells]
};

// The angular step moves the point farthest from the scan origin (max_range_m) by at most one cell:
// acos(1 - r^2 / (2 d^2)) (Hess et al. 2016, section V; Olson 2009), capped at the angular window.
SearchSpace MakeSearchSpace(double resolution_m, double max_range_m, double linear_window_m, double angular_window_rad);

// Where a ScanMatchGrid's cells are: all a discretisation needs.
struct CellGeometry {
  explicit CellGeometry(const ScanMatchGrid& grid) : origin_m(grid.origin_m()), resolution_m(grid.resolution_m()) {}
  int CellX(double x_m) const { return ClampedCell((x_m - origin_m.x()) / resolution_m); }
  int CellY(double y_m) const { return ClampedCell((y_m - origin_m.y()) / resolution_m); }
  // Far outside any grid, but search offsets added to it cannot overflow an int.
  static int ClampedCell(double cells) { return static_cast<int>(std::floor(std::clamp(cells, -1e9, 1e9))); }
  Eigen::Vector2d origin_m;
  double resolution_m;
};

// The scan's points at one candidate yaw, as grid cell indices at (dx, dy) = (0, 0).
struct DiscreteScan {
  std::vector<int> x;
  std::vector<int> y;
};

// The points rotated by (initial yaw + a * step) and translated by the initial translation, as cells of `grid`.
DiscreteScan DiscretizeScan(const CellGeometry& grid, const ScanPointCloud& scan, const Rigid2d& initial_T_grid_scan,
                            double yaw_offset_rad);

// Weights of the points and their sum's inverse, shared by every score of one match.
struct ScanWeights {
  explicit ScanWeights(const ScanPointCloud& scan);
  bool unit = true;           // all weights 1: no multiplications
  std::vector<double> value;  // empty when unit
  double inverse_sum = 0.0;
};

// Weighted mean of grid.Value over the points shifted by (dx, dy). Sums in point order in double, so a
// grid whose values are all >= another's gives a score >= that grid's (rounding is monotone): max-pooled
// scores are exact upper bounds.
template <typename Grid>
double ScoreCandidate(const Grid& grid, const DiscreteScan& scan, const ScanWeights& weights, int dx, int dy) {
  double sum = 0.0;
  const std::size_t n = scan.x.size();
  if (weights.unit) {
    for (std::size_t i = 0; i < n; ++i) sum += grid.Value(scan.x[i] + dx, scan.y[i] + dy);
  } else {
    for (std::size_t i = 0; i < n; ++i) sum += weights.value[i] * grid.Value(scan.x[i] + dx, scan.y[i] + dy);
  }
  return sum * weights.inverse_sum;
}

struct Candidate {
  int a = 0;
  int dx = 0;
  int dy = 0;
  double score = -1.0;
};

// The total order of results: higher score; among equal scores the candidate nearest the initial guess
// (|a|, then |dx| + |dy|), then the lexicographically smallest (a, dx, dy).
bool IsBetter(const Candidate& lhs, const Candidate& rhs);

// The prior of the correlative matcher: exp(-(w_t |t - t0|^2 + w_r (yaw - yaw0)^2)).
struct DeltaPrior {
  double translation_weight = 0.0;  // per m^2
  double rotation_weight = 0.0;     // per rad^2
  bool enabled() const { return translation_weight > 0.0 || rotation_weight > 0.0; }
  double Factor(const SearchSpace& space, int a, int dx, int dy) const;
};

// Reference: scores every candidate of `space` on the fine grid (window 1), times the prior. For tests and
// benchmarks; the matchers return the same candidate faster.
Candidate ExhaustiveSearch(const MaxPoolGrid& fine, const std::vector<DiscreteScan>& scans, const ScanWeights& weights,
                           const SearchSpace& space, const DeltaPrior& prior);

// One DiscreteScan per a in [-space.angle_steps, space.angle_steps] (index a + angle_steps).
std::vector<DiscreteScan> DiscretizeAllAngles(const CellGeometry& grid, const ScanPointCloud& scan,
                                              const Rigid2d& initial_T_grid_scan, const SearchSpace& space);

// The pose of a candidate.
Rigid2d CandidatePose(const Rigid2d& initial_T_grid_scan, const SearchSpace& space, const Candidate& c);

}  // namespace scan_matching_internal
}  // namespace fleetslam
