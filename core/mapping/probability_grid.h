// A 2D occupancy grid holding log-odds per cell (binary Bayes filter, seed 003 section 4.1.1), stored in
// square tiles allocated on first touch, so memory grows with the area observed and not with time.
//
// Cell (i, j) covers world x in [i*res, (i+1)*res) and y in [j*res, (j+1)*res); the grid's origin is the
// world-frame origin. A cell never updated is unknown (no value), which is not the same as probability 0.5.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace fleetslam {

struct CellIndex {
  int64_t x = 0;
  int64_t y = 0;
  bool operator==(const CellIndex& o) const { return x == o.x && y == o.y; }
  bool operator!=(const CellIndex& o) const { return !(*this == o); }
};

// Inclusive cell bounds.
struct CellBounds {
  CellIndex min;
  CellIndex max;
};

struct ProbabilityGridOptions {
  double resolution_m = 0.2;
  int tile_size_cells = 128;
  // Clamping keeps cells able to change their mind (seed 003 section 4.2.1: values must not saturate).
  float min_log_odds = -4.0f;
  float max_log_odds = 4.0f;

  bool IsValid(std::string* error) const;
};

class ProbabilityGrid {
 public:
  explicit ProbabilityGrid(const ProbabilityGridOptions& options);
  ProbabilityGrid(ProbabilityGrid&&) noexcept = default;
  ProbabilityGrid& operator=(ProbabilityGrid&&) noexcept = default;
  // A deep copy (copying is explicit: a grid can hold hundreds of MB).
  ProbabilityGrid Copy() const;

  double resolution_m() const { return options_.resolution_m; }
  CellIndex CellOf(const Eigen::Vector2d& p_world_m) const;
  Eigen::Vector2d CellCenter(const CellIndex& cell) const;

  // Equation (4.4) of seed 003: l_t = l_{t-1} + log(p / (1 - p)) - l_0 with the prior l_0 = 0, clamped.
  void AddLogOdds(const CellIndex& cell, float delta_log_odds);
  std::optional<float> LogOdds(const CellIndex& cell) const;
  // Equation (4.5): p = 1 - 1 / (1 + exp(l)); nullopt for unknown cells.
  std::optional<double> Probability(const CellIndex& cell) const;

  // Bounds of all allocated tiles, or nullopt when nothing was observed.
  std::optional<CellBounds> KnownBounds() const;
  std::size_t tile_count() const { return tiles_.size(); }
  std::size_t MemoryBytes() const;

  const ProbabilityGridOptions& options() const { return options_; }
  int tile_size_cells() const { return options_.tile_size_cells; }
  float min_log_odds() const { return options_.min_log_odds; }
  float max_log_odds() const { return options_.max_log_odds; }
  // The log-odds of the tile holding `cell` (allocated NaN = unknown when new), row-major from *first_cell,
  // for writers that visit many cells of one tile (AddSubmapToGrid); they clamp as AddLogOdds does.
  float* MutableTile(const CellIndex& cell, CellIndex* first_cell);
  // Calls visit(first_cell, log_odds) for every allocated tile, where log_odds holds tile_size_cells()^2
  // values (NaN = unknown), row-major (row = y) from first_cell. For whole-grid passes without a lookup per
  // cell (e.g. placing a submap in the world, submap_2d.h).
  template <typename Visit>
  void ForEachTile(Visit&& visit) const {
    const int64_t n = options_.tile_size_cells;
    for (const auto& [key, tile] : tiles_) {
      const auto tx = static_cast<int32_t>(static_cast<uint32_t>(key >> 32));
      const auto ty = static_cast<int32_t>(static_cast<uint32_t>(key & 0xffffffffu));
      visit(CellIndex{tx * n, ty * n}, static_cast<const float*>(tile->log_odds.data()));
    }
  }

 private:
  struct Tile {
    std::vector<float> log_odds;  // NaN = unknown
  };
  Tile& TileAt(int64_t tx, int64_t ty);  // allocated when new
  static int64_t FloorDiv(int64_t a, int64_t b);
  static uint64_t TileKey(int64_t tx, int64_t ty);

  ProbabilityGridOptions options_;
  std::unordered_map<uint64_t, std::unique_ptr<Tile>> tiles_;
  std::optional<CellBounds> tile_bounds_;  // in tile indices
};

// log(p / (1 - p)).
float ProbabilityToLogOdds(double p);

}  // namespace fleetslam
