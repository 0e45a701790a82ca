// The grid every scan matcher looks points up in: a dense, rectangular copy of a region of a ProbabilityGrid
// (a submap, or the map around the vehicle), as occupancy probabilities, optionally smoothed by the Gaussian
// blur of seed 003 section 4.5.1 (eq. 2.9).
//
// Frames: the grid frame is the ProbabilityGrid's world frame. Cell (ix, iy) covers
// x in [origin_x + ix * res, origin_x + (ix + 1) * res) and likewise y; cell (0, 0) is the lower-left cell of a
// border of unknown cells that is added around the region, so that bicubic interpolation (4 x 4 cells) and
// the blur see "unknown" beyond the region instead of a clamped edge value.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/mapping/probability_grid.h"

namespace fleetslam {

struct ScanMatchGridOptions {
  // The probability of a cell never observed, inside and outside the region. A scan point there scores like
  // observed free space (Cartographer's choice, its kMinProbability), so a match is not drawn into unexplored
  // space, yet it is not a contradiction either.
  double unknown_probability = 0.1;
  // The standard deviation of the Gaussian blur (seed 003 section 4.5.1), 0 = none. The blur widens each
  // obstacle to the spread of the radar's position error (range noise, azimuth error times range), which the
  // Ceres matcher needs for its gradient to reach beyond one cell; the kernel is truncated at 3 sigma and
  // normalised, so it preserves the mean and lowers peaks (scores on a blurred grid are lower).
  double smoothing_sigma_m = 0.0;
  // Larger regions are refused with RESOURCE_EXHAUSTED (4 bytes per cell).
  std::size_t max_cells = std::size_t{64} * 1024 * 1024;

  bool IsValid(std::string* error) const;
};

class ScanMatchGrid {
 public:
  // Copies `region` (inclusive cell bounds of `grid`; nullopt: every known tile). INVALID_ARGUMENT for bad
  // options or an inverted region, FAILED_PRECONDITION for an empty grid without a region,
  // RESOURCE_EXHAUSTED above options.max_cells.
  static StatusOr<ScanMatchGrid> FromProbabilityGrid(const ProbabilityGrid& grid,
                                                     const std::optional<CellBounds>& region,
                                                     const ScanMatchGridOptions& options);
  // From raw values: `probabilities` row-major, row 0 at the lowest y, width x height cells of
  // `resolution_m`, the lower-left corner of the first cell at `origin_m` (grid frame); NaN = unknown.
  static StatusOr<ScanMatchGrid> FromProbabilities(double resolution_m, const Eigen::Vector2d& origin_m, int width,
                                                   int height, const std::vector<float>& probabilities,
                                                   const ScanMatchGridOptions& options);

  double resolution_m() const { return resolution_m_; }
  // Lower-left corner of cell (0, 0) (the padded border's corner), in the grid frame.
  const Eigen::Vector2d& origin_m() const { return origin_m_; }
  int width() const { return width_; }    // cells along x, padding included
  int height() const { return height_; }  // cells along y, padding included
  float unknown_probability() const { return unknown_probability_; }

  // The cell containing a point given in the grid frame (may be outside the grid).
  int CellX(double x_m) const;
  int CellY(double y_m) const;
  // Cell value; unknown_probability() outside the grid.
  float Value(int ix, int iy) const {
    if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return unknown_probability_;
    return values_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix)];
  }
  // Row-major storage (row = iy), width() * height() values, for ceres::Grid2D.
  const float* data() const { return values_.data(); }
  std::size_t MemoryBytes() const { return values_.size() * sizeof(float); }

 private:
  ScanMatchGrid() = default;

  double resolution_m_ = 0.0;
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();
  int width_ = 0;
  int height_ = 0;
  float unknown_probability_ = 0.0f;
  std::vector<float> values_;
};

}  // namespace fleetslam
