// The "live" grid around one vehicle: static radar detections fused over time with the exponential
// forgetting of seed 000 section 3.2, eq. (6):
//
//   log Odd(s | z) = V_meas(z) + omega * log Odd(s)
//
// so the latest frames dominate and what the vehicle saw long ago fades back to unknown (log-odds 0). omega
// is applied per update with the time since the previous one, omega = 0.5^(dt / half_life_s), so the result
// does not depend on the radar cycle rate. V_meas is the ray sensor model of the map
// (core/mapping/ray_insertion.h, seed 003 section 4.2.1).
//
// The grid is a square window of cells in the world frame (the CellIndex convention of ProbabilityGrid),
// centred on the vehicle and scrolled with it by whole cells (a torus buffer: cells leaving the window are
// cleared). Fixed memory, whatever the distance driven.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mapping/grid_raster.h"
#include "core/mapping/probability_grid.h"
#include "core/mapping/ray_insertion.h"

namespace fleetslam {

struct LiveGridOptions {
  double resolution_m = 0.2;
  double size_m = 100.0;      // side of the square window centred on the vehicle
  double half_life_s = 4.0;   // omega = 0.5^(dt / half_life_s)
  float min_log_odds = -4.0f;
  float max_log_odds = 4.0f;
  RayInsertionOptions sensor;

  bool IsValid(std::string* error) const;
};

// The window's log-odds copied out, for a reader that resamples them (core/engine/merged_view.h): cell (i, j)
// of the window is the grid's cell (min.x + i, min.y + j), in the frame the grid is kept in.
struct LiveGridWindow {
  double resolution_m = 0.0;
  CellIndex min{0, 0};
  int size_cells = 0;       // cells a side; 0 before the first update
  int64_t stamp_ns = 0;     // of the latest update
  std::vector<float> log_odds;  // size_cells * size_cells, row-major from the window's bottom row (min y)

  float at(int i, int j) const {
    return log_odds[static_cast<std::size_t>(j) * static_cast<std::size_t>(size_cells) + static_cast<std::size_t>(i)];
  }
};

class LiveGrid {
 public:
  explicit LiveGrid(const LiveGridOptions& options);  // options must be valid

  // Forgets (eq. 6) for the time since the previous update, moves the window to `centre_world_m`, then adds
  // the rays (in the same frame as the centre). Stamps going backwards forget nothing. "World" is whichever
  // frame the caller keeps the grid in: the engine keeps it in the continuous frame (docs/frames.md).
  void Update(int64_t stamp_ns, const Eigen::Vector2d& centre_world_m, const std::vector<Ray>& rays_world);

  double resolution_m() const { return options_.resolution_m; }
  const LiveGridOptions& options() const { return options_; }
  int size_cells() const { return size_; }
  CellIndex CellOf(const Eigen::Vector2d& p_world_m) const;
  Eigen::Vector2d CellCenter(const CellIndex& cell) const;
  // The window's cells (inclusive bounds).
  CellBounds window() const { return {min_, {min_.x + size_ - 1, min_.y + size_ - 1}}; }
  bool Contains(const CellIndex& cell) const;
  // 0 (unknown) outside the window or where nothing was seen recently.
  float LogOdds(const CellIndex& cell) const;
  double Probability(const CellIndex& cell) const;
  int64_t stamp_ns() const { return stamp_ns_; }

  // The window as a raster (cells with |log-odds| below 0.05, i.e. within ~1 % of 0.5, are unknown).
  GridRaster Raster() const;
  // The raw log-odds of the window (a copy: two memcpy per row, no exp); empty before the first update.
  LiveGridWindow Window() const;

 private:
  std::size_t Slot(const CellIndex& cell) const;
  void MoveTo(const CellIndex& new_min);
  void ClearColumn(int64_t x);
  void ClearRow(int64_t y);

  LiveGridOptions options_;
  int size_ = 0;
  CellIndex min_{0, 0};
  bool placed_ = false;
  int64_t stamp_ns_ = 0;
  std::vector<float> log_odds_;  // size_ x size_, torus-indexed by world cell
};

}  // namespace fleetslam
