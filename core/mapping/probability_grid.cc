#include "core/mapping/probability_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/option_checks.h"

namespace fleetslam {

// A tile holds tile_size_cells^2 floats: 4096 is 64 MiB. The clamps must leave room for both free (< 0) and
// occupied (> 0) cells.
bool ProbabilityGridOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("resolution_m", resolution_m)
      .InClosed("tile_size_cells", tile_size_cells, 1, 4096)
      .Below("min_log_odds", min_log_odds, 0.0)
      .Above("max_log_odds", max_log_odds, 0.0)
      .ok();
}

float ProbabilityToLogOdds(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

ProbabilityGrid::ProbabilityGrid(const ProbabilityGridOptions& options) : options_(options) {}

ProbabilityGrid ProbabilityGrid::Copy() const {
  ProbabilityGrid copy(options_);
  for (const auto& [key, tile] : tiles_) copy.tiles_.emplace(key, std::make_unique<Tile>(*tile));
  copy.tile_bounds_ = tile_bounds_;
  return copy;
}

int64_t ProbabilityGrid::FloorDiv(int64_t a, int64_t b) {
  int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

uint64_t ProbabilityGrid::TileKey(int64_t tx, int64_t ty) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(tx)) << 32) | static_cast<uint32_t>(ty);
}

CellIndex ProbabilityGrid::CellOf(const Eigen::Vector2d& p) const {
  return {static_cast<int64_t>(std::floor(p.x() / options_.resolution_m)),
          static_cast<int64_t>(std::floor(p.y() / options_.resolution_m))};
}

Eigen::Vector2d ProbabilityGrid::CellCenter(const CellIndex& c) const {
  return {(static_cast<double>(c.x) + 0.5) * options_.resolution_m,
          (static_cast<double>(c.y) + 0.5) * options_.resolution_m};
}

ProbabilityGrid::Tile& ProbabilityGrid::TileAt(int64_t tx, int64_t ty) {
  const int64_t n = options_.tile_size_cells;
  auto& tile = tiles_[TileKey(tx, ty)];
  if (!tile) {
    tile = std::make_unique<Tile>();
    tile->log_odds.assign(static_cast<std::size_t>(n * n), std::numeric_limits<float>::quiet_NaN());
    if (!tile_bounds_) {
      tile_bounds_ = CellBounds{{tx, ty}, {tx, ty}};
    } else {
      tile_bounds_->min = {std::min(tile_bounds_->min.x, tx), std::min(tile_bounds_->min.y, ty)};
      tile_bounds_->max = {std::max(tile_bounds_->max.x, tx), std::max(tile_bounds_->max.y, ty)};
    }
  }
  return *tile;
}

float* ProbabilityGrid::MutableTile(const CellIndex& cell, CellIndex* first_cell) {
  const int64_t n = options_.tile_size_cells;
  const int64_t tx = FloorDiv(cell.x, n), ty = FloorDiv(cell.y, n);
  *first_cell = CellIndex{tx * n, ty * n};
  return TileAt(tx, ty).log_odds.data();
}

void ProbabilityGrid::AddLogOdds(const CellIndex& cell, float delta) {
  const int64_t n = options_.tile_size_cells;
  const int64_t tx = FloorDiv(cell.x, n), ty = FloorDiv(cell.y, n);
  Tile* tile = &TileAt(tx, ty);
  float& v = tile->log_odds[static_cast<std::size_t>((cell.y - ty * n) * n + (cell.x - tx * n))];
  const float current = std::isnan(v) ? 0.0f : v;
  v = std::clamp(current + delta, options_.min_log_odds, options_.max_log_odds);
}

std::optional<float> ProbabilityGrid::LogOdds(const CellIndex& cell) const {
  const int64_t n = options_.tile_size_cells;
  const int64_t tx = FloorDiv(cell.x, n), ty = FloorDiv(cell.y, n);
  const auto it = tiles_.find(TileKey(tx, ty));
  if (it == tiles_.end()) return std::nullopt;
  const float v = it->second->log_odds[static_cast<std::size_t>((cell.y - ty * n) * n + (cell.x - tx * n))];
  if (std::isnan(v)) return std::nullopt;
  return v;
}

std::optional<double> ProbabilityGrid::Probability(const CellIndex& cell) const {
  const auto l = LogOdds(cell);
  if (!l) return std::nullopt;
  return 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(*l)));
}

std::optional<CellBounds> ProbabilityGrid::KnownBounds() const {
  if (!tile_bounds_) return std::nullopt;
  const int64_t n = options_.tile_size_cells;
  return CellBounds{{tile_bounds_->min.x * n, tile_bounds_->min.y * n},
                    {(tile_bounds_->max.x + 1) * n - 1, (tile_bounds_->max.y + 1) * n - 1}};
}

std::size_t ProbabilityGrid::MemoryBytes() const {
  const auto cells = static_cast<std::size_t>(options_.tile_size_cells) * options_.tile_size_cells;
  return tiles_.size() * (sizeof(Tile) + cells * sizeof(float));
}

}  // namespace fleetslam
