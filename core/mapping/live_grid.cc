#include "core/mapping/live_grid.h"

#include <algorithm>
#include <cmath>

#include "core/common/option_checks.h"

namespace fleetslam {
namespace {

int64_t Mod(int64_t a, int64_t n) {
  const int64_t r = a % n;
  return r < 0 ? r + n : r;
}

}  // namespace

// Between 4 and 8192 cells a side (a 256 MiB window).
bool LiveGridOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("resolution_m", resolution_m)
      .AtLeast("size_m", size_m, "4 * resolution_m", 4.0 * resolution_m)
      .AtMost("size_m", size_m, "8192 * resolution_m", 8192.0 * resolution_m)
      .Positive("half_life_s", half_life_s)
      .Below("min_log_odds", min_log_odds, 0.0)
      .Above("max_log_odds", max_log_odds, 0.0)
      .Member("sensor", sensor)
      .ok();
}

LiveGrid::LiveGrid(const LiveGridOptions& options)
    : options_(options),
      size_(static_cast<int>(std::ceil(options.size_m / options.resolution_m - 1e-9))),
      log_odds_(static_cast<std::size_t>(size_) * static_cast<std::size_t>(size_), 0.0f) {}

CellIndex LiveGrid::CellOf(const Eigen::Vector2d& p) const {
  return {static_cast<int64_t>(std::floor(p.x() / options_.resolution_m)),
          static_cast<int64_t>(std::floor(p.y() / options_.resolution_m))};
}

Eigen::Vector2d LiveGrid::CellCenter(const CellIndex& c) const {
  return {(static_cast<double>(c.x) + 0.5) * options_.resolution_m, (static_cast<double>(c.y) + 0.5) * options_.resolution_m};
}

bool LiveGrid::Contains(const CellIndex& c) const {
  return placed_ && c.x >= min_.x && c.y >= min_.y && c.x < min_.x + size_ && c.y < min_.y + size_;
}

std::size_t LiveGrid::Slot(const CellIndex& c) const {
  return static_cast<std::size_t>(Mod(c.y, size_)) * static_cast<std::size_t>(size_) + static_cast<std::size_t>(Mod(c.x, size_));
}

float LiveGrid::LogOdds(const CellIndex& c) const { return Contains(c) ? log_odds_[Slot(c)] : 0.0f; }

double LiveGrid::Probability(const CellIndex& c) const { return 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(LogOdds(c)))); }

void LiveGrid::ClearColumn(int64_t x) {
  const std::size_t col = static_cast<std::size_t>(Mod(x, size_));
  for (int r = 0; r < size_; ++r) log_odds_[static_cast<std::size_t>(r) * static_cast<std::size_t>(size_) + col] = 0.0f;
}

void LiveGrid::ClearRow(int64_t y) {
  const auto row = log_odds_.begin() + static_cast<std::ptrdiff_t>(Mod(y, size_) * size_);
  std::fill(row, row + size_, 0.0f);
}

void LiveGrid::MoveTo(const CellIndex& new_min) {
  if (!placed_ || std::abs(new_min.x - min_.x) >= size_ || std::abs(new_min.y - min_.y) >= size_) {
    std::fill(log_odds_.begin(), log_odds_.end(), 0.0f);
  } else {
    // Columns / rows that enter the window reuse the slots of those that leave it.
    for (int64_t x = min_.x; x < new_min.x; ++x) ClearColumn(x);
    for (int64_t x = new_min.x + size_; x < min_.x + size_; ++x) ClearColumn(x);
    for (int64_t y = min_.y; y < new_min.y; ++y) ClearRow(y);
    for (int64_t y = new_min.y + size_; y < min_.y + size_; ++y) ClearRow(y);
  }
  min_ = new_min;
  placed_ = true;
}

void LiveGrid::Update(int64_t stamp_ns, const Eigen::Vector2d& centre_world_m, const std::vector<Ray>& rays_world) {
  if (placed_ && stamp_ns > stamp_ns_) {
    const double dt_s = 1e-9 * static_cast<double>(stamp_ns - stamp_ns_);
    const float omega = static_cast<float>(std::pow(0.5, dt_s / options_.half_life_s));
    for (float& l : log_odds_) l *= omega;
  }
  if (!placed_ || stamp_ns > stamp_ns_) stamp_ns_ = stamp_ns;
  const CellIndex c = CellOf(centre_world_m);
  MoveTo({c.x - size_ / 2, c.y - size_ / 2});
  const auto cell_of = [this](const Eigen::Vector2d& p) { return CellOf(p); };
  for (const Ray& ray : rays_world) {
    TraceRay(
        ray, options_.sensor, options_.resolution_m, cell_of,
        [&](const CellIndex& cell, float update) {
          if (!Contains(cell)) return;
          float& l = log_odds_[Slot(cell)];
          l = std::clamp(l + update, options_.min_log_odds, options_.max_log_odds);
        },
        [this](const CellIndex& cell) { return Contains(cell) ? log_odds_[Slot(cell)] : 0.0f; });
  }
}

GridRaster LiveGrid::Raster() const {
  GridRaster r;
  r.resolution_m = options_.resolution_m;
  r.origin_x_m = static_cast<double>(min_.x) * options_.resolution_m;
  r.origin_y_m = static_cast<double>(min_.y) * options_.resolution_m;
  r.width = r.height = static_cast<uint32_t>(size_);
  r.cells.assign(static_cast<std::size_t>(size_) * static_cast<std::size_t>(size_), kUnknownCell);
  if (!placed_) return r;
  for (int row = 0; row < size_; ++row) {
    for (int col = 0; col < size_; ++col) {
      const float l = log_odds_[Slot({min_.x + col, min_.y + row})];
      if (std::abs(l) < 0.05f) continue;
      const double p = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(l)));
      r.cells[static_cast<std::size_t>(row) * static_cast<std::size_t>(size_) + static_cast<std::size_t>(col)] =
          static_cast<uint8_t>(std::lround(100.0 * p));
    }
  }
  return r;
}

LiveGridWindow LiveGrid::Window() const {
  LiveGridWindow w;
  w.resolution_m = options_.resolution_m;
  w.stamp_ns = stamp_ns_;
  if (!placed_) return w;
  w.min = min_;
  w.size_cells = size_;
  const auto n = static_cast<std::size_t>(size_);
  w.log_odds.resize(n * n);
  // A row of the torus starts at the slot of column min_.x and wraps once.
  const auto first_col = static_cast<std::size_t>(Mod(min_.x, size_));
  for (int row = 0; row < size_; ++row) {
    const float* slots = log_odds_.data() + static_cast<std::size_t>(Mod(min_.y + row, size_)) * n;
    float* out = w.log_odds.data() + static_cast<std::size_t>(row) * n;
    std::copy(slots + first_col, slots + n, out);
    std::copy(slots, slots + first_col, out + (n - first_col));
  }
  return w;
}

}  // namespace fleetslam
