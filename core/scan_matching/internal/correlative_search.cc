#include "core/scan_matching/internal/correlative_search.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <tuple>

namespace fleetslam {
namespace scan_matching_internal {
namespace {

// out[i] = max(in[i], ..., in[i + w - 1]) for i in [0, n - w] (van Herk 1992, Gil & Werman 1993): block-wise
// prefix maxima g and suffix maxima h, out[i] = max(h[i], g[i + w - 1]).
void RunningMax(const std::vector<float>& in, int w, std::vector<float>* g, std::vector<float>* h,
                std::vector<float>* out) {
  const std::size_t n = in.size();
  const auto block = static_cast<std::size_t>(w);
  g->resize(n);
  h->resize(n);
  for (std::size_t start = 0; start < n; start += block) {
    const std::size_t end = std::min(n, start + block);
    (*g)[start] = in[start];
    for (std::size_t i = start + 1; i < end; ++i) (*g)[i] = std::max((*g)[i - 1], in[i]);
    (*h)[end - 1] = in[end - 1];
    for (std::size_t i = end - 1; i > start; --i) (*h)[i - 1] = std::max((*h)[i], in[i - 1]);
  }
  out->resize(n - block + 1);
  for (std::size_t i = 0; i + block <= n; ++i) (*out)[i] = std::max((*h)[i], (*g)[i + block - 1]);
}

}  // namespace

MaxPoolGrid::MaxPoolGrid(const ScanMatchGrid& grid, int window_cells)
    : window_cells_(std::max(1, window_cells)),
      offset_(window_cells_ - 1),
      width_(grid.width() + window_cells_ - 1),
      height_(grid.height() + window_cells_ - 1),
      unknown_(grid.unknown_probability()) {
  const int w = window_cells_;
  const int pad = w - 1;
  if (w == 1) {  // the grid itself
    values_.assign(grid.data(), grid.data() + static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
    return;
  }
  // Pass 1, along x: rows of the source grid padded with w - 1 unknown cells at both ends.
  std::vector<float> row_max(static_cast<std::size_t>(width_) * static_cast<std::size_t>(grid.height()));
  std::vector<float> line, g, h, out;
  for (int iy = 0; iy < grid.height(); ++iy) {
    line.assign(static_cast<std::size_t>(grid.width() + 2 * pad), unknown_);
    const float* source = grid.data() + static_cast<std::size_t>(iy) * static_cast<std::size_t>(grid.width());
    std::copy(source, source + grid.width(), line.begin() + pad);
    RunningMax(line, w, &g, &h, &out);
    std::copy(out.begin(), out.end(), row_max.begin() + static_cast<std::ptrdiff_t>(iy) * width_);
  }
  // Pass 2, along y, on the row maxima: the same running max with whole rows as elements (row-major
  // friendly). Row p of the padded column is row p - pad of row_max, unknown outside.
  const int rows = grid.height() + 2 * pad;
  const auto W = static_cast<std::size_t>(width_);
  std::vector<float> unknown_row(W, unknown_);
  const auto padded_row = [&](int p) {
    const int iy = p - pad;
    return (iy < 0 || iy >= grid.height()) ? unknown_row.data() : row_max.data() + static_cast<std::size_t>(iy) * W;
  };
  std::vector<float> prefix(static_cast<std::size_t>(rows) * W), suffix(static_cast<std::size_t>(rows) * W);
  const auto row_of = [W](std::vector<float>& v, int p) { return v.data() + static_cast<std::size_t>(p) * W; };
  for (int start = 0; start < rows; start += w) {
    const int end = std::min(rows, start + w);
    std::copy(padded_row(start), padded_row(start) + W, row_of(prefix, start));
    for (int p = start + 1; p < end; ++p) {
      const float* in = padded_row(p);
      const float* prev = row_of(prefix, p - 1);
      float* g_row = row_of(prefix, p);
      for (std::size_t x = 0; x < W; ++x) g_row[x] = std::max(prev[x], in[x]);
    }
    std::copy(padded_row(end - 1), padded_row(end - 1) + W, row_of(suffix, end - 1));
    for (int p = end - 2; p >= start; --p) {
      const float* in = padded_row(p);
      const float* next = row_of(suffix, p + 1);
      float* h_row = row_of(suffix, p);
      for (std::size_t x = 0; x < W; ++x) h_row[x] = std::max(next[x], in[x]);
    }
  }
  values_.resize(static_cast<std::size_t>(height_) * W);
  for (int y = 0; y < height_; ++y) {
    const float* h_row = suffix.data() + static_cast<std::size_t>(y) * W;
    const float* g_row = prefix.data() + static_cast<std::size_t>(y + w - 1) * W;
    float* value_row = values_.data() + static_cast<std::size_t>(y) * W;
    for (std::size_t x = 0; x < W; ++x) value_row[x] = std::max(h_row[x], g_row[x]);
  }
}

MaxPoolGrid MaxPoolGrid::Doubled(const MaxPoolGrid& finer) {
  MaxPoolGrid g;
  const int w = finer.window_cells_;
  g.window_cells_ = 2 * w;
  g.offset_ = g.window_cells_ - 1;
  // The source grid's size is finer's minus its extension.
  g.width_ = finer.width_ + w;
  g.height_ = finer.height_ + w;
  g.unknown_ = finer.unknown_;
  g.values_.resize(static_cast<std::size_t>(g.width_) * static_cast<std::size_t>(g.height_));
  for (int y = 0; y < g.height_; ++y) {
    const int iy = y - g.offset_;
    for (int x = 0; x < g.width_; ++x) {
      const int ix = x - g.offset_;
      g.values_[static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width_) + static_cast<std::size_t>(x)] =
          std::max(std::max(finer.Value(ix, iy), finer.Value(ix + w, iy)),
                   std::max(finer.Value(ix, iy + w), finer.Value(ix + w, iy + w)));
    }
  }
  return g;
}

void MaxPoolGrid::MapValues(const std::function<float(float)>& f) {
  for (float& v : values_) v = f(v);
  unknown_ = f(unknown_);
}

SearchSpace MakeSearchSpace(double resolution_m, double max_range_m, double linear_window_m,
                            double angular_window_rad) {
  SearchSpace s;
  s.resolution_m = resolution_m;
  s.linear_cells = static_cast<int>(std::ceil(linear_window_m / resolution_m - 1e-9));
  if (angular_window_rad <= 0.0) return s;
  double step = kPi;
  if (max_range_m > 0.5 * resolution_m) {
    step = std::acos(1.0 - resolution_m * resolution_m / (2.0 * max_range_m * max_range_m));
  }
  s.angular_step_rad = std::min(step, angular_window_rad);
  s.angle_steps = static_cast<int>(std::ceil(angular_window_rad / s.angular_step_rad - 1e-9));
  return s;
}

DiscreteScan DiscretizeScan(const CellGeometry& grid, const ScanPointCloud& scan, const Rigid2d& initial_T_grid_scan,
                            double yaw_offset_rad) {
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(initial_T_grid_scan.yaw_rad() + yaw_offset_rad).toRotationMatrix();
  const Eigen::Vector2d& t = initial_T_grid_scan.translation();
  DiscreteScan d;
  d.x.reserve(scan.points_scan_m.size());
  d.y.reserve(scan.points_scan_m.size());
  for (const Eigen::Vector2d& p : scan.points_scan_m) {
    const Eigen::Vector2d q = R * p + t;
    d.x.push_back(grid.CellX(q.x()));
    d.y.push_back(grid.CellY(q.y()));
  }
  return d;
}

std::vector<DiscreteScan> DiscretizeAllAngles(const CellGeometry& grid, const ScanPointCloud& scan,
                                              const Rigid2d& initial_T_grid_scan, const SearchSpace& space) {
  std::vector<DiscreteScan> scans;
  scans.reserve(static_cast<std::size_t>(2 * space.angle_steps + 1));
  for (int a = -space.angle_steps; a <= space.angle_steps; ++a) {
    scans.push_back(DiscretizeScan(grid, scan, initial_T_grid_scan, a * space.angular_step_rad));
  }
  return scans;
}

ScanWeights::ScanWeights(const ScanPointCloud& scan) {
  double sum = 0.0;
  for (std::size_t i = 0; i < scan.points_scan_m.size(); ++i) {
    const double w = scan.weight(i);
    if (w != 1.0) unit = false;
    sum += w;
  }
  if (!unit) value = scan.weights;
  inverse_sum = sum > 0.0 ? 1.0 / sum : 0.0;
}

bool IsBetter(const Candidate& lhs, const Candidate& rhs) {
  if (lhs.score != rhs.score) return lhs.score > rhs.score;
  const auto key = [](const Candidate& c) {
    return std::make_tuple(std::abs(c.a), std::abs(c.dx) + std::abs(c.dy), c.a, c.dx, c.dy);
  };
  return key(lhs) < key(rhs);
}

double DeltaPrior::Factor(const SearchSpace& space, int a, int dx, int dy) const {
  const double d2_cells = static_cast<double>(dx) * dx + static_cast<double>(dy) * dy;
  const double yaw = a * space.angular_step_rad;
  return std::exp(-(translation_weight * space.resolution_m * space.resolution_m * d2_cells +
                    rotation_weight * yaw * yaw));
}

Candidate ExhaustiveSearch(const MaxPoolGrid& fine, const std::vector<DiscreteScan>& scans, const ScanWeights& weights,
                           const SearchSpace& space, const DeltaPrior& prior) {
  Candidate best;
  best.score = -1.0;
  bool first = true;
  for (int a = -space.angle_steps; a <= space.angle_steps; ++a) {
    const DiscreteScan& scan = scans[static_cast<std::size_t>(a + space.angle_steps)];
    for (int dy = -space.linear_cells; dy <= space.linear_cells; ++dy) {
      for (int dx = -space.linear_cells; dx <= space.linear_cells; ++dx) {
        Candidate c{a, dx, dy, ScoreCandidate(fine, scan, weights, dx, dy)};
        if (prior.enabled()) c.score *= prior.Factor(space, a, dx, dy);
        if (first || IsBetter(c, best)) best = c;
        first = false;
      }
    }
  }
  return best;
}

Rigid2d CandidatePose(const Rigid2d& initial_T_grid_scan, const SearchSpace& space, const Candidate& c) {
  return Rigid2d(initial_T_grid_scan.translation() + space.resolution_m * Eigen::Vector2d(c.dx, c.dy),
                 initial_T_grid_scan.yaw_rad() + c.a * space.angular_step_rad);
}

}  // namespace scan_matching_internal
}  // namespace fleetslam
