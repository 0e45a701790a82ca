#include "core/boundaries/band_ransac.h"

#include <algorithm>
#include <cmath>
#include <Eigen/Dense>
#include <random>

#include "core/common/option_checks.h"

namespace fleetslam {
namespace {

// Per column of the ROI raster, prefix counts over its rows: count(col, rows [r0, r1]) in O(1).
class BandTemplate {
 public:
  BandTemplate(const std::vector<Eigen::Vector2d>& pts, double s0, double d0, int cols, int rows, double cell)
      : s0_(s0), d0_(d0), cell_(cell), cols_(cols), rows_(rows),
        prefix_(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows + 1), 0) {
    for (const auto& p : pts) {
      const int c = Col(p.x()), r = Row(p.y());
      if (c < 0 || c >= cols_ || r < 0 || r >= rows_) continue;
      ++prefix_[Index(c, r + 1)];
    }
    for (int c = 0; c < cols_; ++c) {
      for (int r = 1; r <= rows_; ++r) prefix_[Index(c, r)] += prefix_[Index(c, r - 1)];
    }
  }
  int Col(double s) const { return static_cast<int>(std::floor((s - s0_) / cell_)); }
  int Row(double d) const { return static_cast<int>(std::floor((d - d0_) / cell_)); }
  int cols() const { return cols_; }
  // Points of column c within [d_lo, d_hi].
  int Count(int c, double d_lo, double d_hi) const {
    const int r0 = std::max(0, Row(d_lo)), r1 = std::min(rows_ - 1, Row(d_hi));
    if (r1 < r0) return 0;
    return prefix_[Index(c, r1 + 1)] - prefix_[Index(c, r0)];
  }
  double ColumnCentre(int c) const { return s0_ + (c + 0.5) * cell_; }

 private:
  std::size_t Index(int c, int r) const { return static_cast<std::size_t>(c) * static_cast<std::size_t>(rows_ + 1) + static_cast<std::size_t>(r); }
  double s0_, d0_, cell_;
  int cols_, rows_;
  std::vector<int> prefix_;
};

}  // namespace

bool BandRansacOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("cell_m", cell_m)
      .Positive("band_width_m", band_width_m)
      .Positive("max_slope", max_slope)
      .AtLeast("max_pairs", max_pairs, 0)
      .AtLeast("max_candidates", max_candidates, 1)
      .NonNegative("min_score", min_score)
      .Positive("coverage_bin_m", coverage_bin_m)
      .ok();
}

std::vector<LineCandidate> FindLineCandidates(const std::vector<Eigen::Vector2d>& pts, double s0, double s1, double d0,
                                              double d1, double expected_slope, const BandRansacOptions& o) {
  std::vector<LineCandidate> out;
  if (pts.empty() || !(s1 > s0) || !(d1 > d0)) return out;
  const int cols = std::max(1, static_cast<int>(std::ceil((s1 - s0) / o.cell_m)));
  const int rows = std::max(1, static_cast<int>(std::ceil((d1 - d0) / o.cell_m)));
  const BandTemplate band(pts, s0, d0, cols, rows, o.cell_m);
  const double half = 0.5 * o.band_width_m;
  const auto score = [&](double a, double b) {
    int n = 0;
    for (int c = 0; c < band.cols(); ++c) {
      const double d = a * band.ColumnCentre(c) + b;
      n += band.Count(c, d - half, d + half);
    }
    return n;
  };

  struct Hypothesis {
    double a, b;
    int score;
  };
  std::vector<Hypothesis> hyps;
  const auto consider = [&](double a, double b) {
    const int sc = score(a, b);
    if (sc >= o.min_score) hyps.push_back({a, b, sc});
  };
  // Lines through single points with the expected slope, then through sampled pairs.
  for (const auto& p : pts) consider(expected_slope, p.y() - expected_slope * p.x());
  const std::size_t n = pts.size();
  const std::size_t all_pairs = n * (n - 1) / 2;
  std::mt19937 rng(o.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  const auto try_pair = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    const double ds = q.x() - p.x();
    if (std::abs(ds) < 2.0 * o.band_width_m) return;  // too close to define a direction
    const double a = (q.y() - p.y()) / ds;
    if (std::abs(a) > o.max_slope) return;           // implausible slope: abandoned
    consider(a, p.y() - a * p.x());
  };
  if (all_pairs <= static_cast<std::size_t>(o.max_pairs)) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) try_pair(pts[i], pts[j]);
  } else {
    for (int k = 0; k < o.max_pairs; ++k) {
      const std::size_t i = pick(rng), j = pick(rng);
      if (i != j) try_pair(pts[i], pts[j]);
    }
  }
  std::sort(hyps.begin(), hyps.end(), [](const Hypothesis& x, const Hypothesis& y) {
    return x.score != y.score ? x.score > y.score : std::abs(x.a) < std::abs(y.a);
  });
  const double s_mid = 0.5 * (s0 + s1);
  const int bins = std::max(1, static_cast<int>(std::ceil((s1 - s0) / o.coverage_bin_m)));
  for (const auto& h : hyps) {
    if (static_cast<int>(out.size()) >= o.max_candidates) break;
    bool distinct = true;
    for (const auto& c : out) {
      if (std::abs((c.a - h.a) * s_mid + (c.b - h.b)) < o.band_width_m) distinct = false;
    }
    if (!distinct) continue;
    // The final RANSAC step: least squares on the band's points (centres the line on the structure, which the
    // sampled cells need not), slope kept within max_slope; then the inliers of the refined line.
    double a = h.a, b = h.b;
    {
      Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
      Eigen::Vector2d y = Eigen::Vector2d::Zero();
      double s_lo = INFINITY, s_hi = -INFINITY, resid = 0.0;
      int n_in = 0;
      for (const auto& p : pts) {
        if (std::abs(p.y() - (a * p.x() + b)) > half) continue;
        const Eigen::Vector2d row(p.x() - s_mid, 1.0);
        A += row * row.transpose();
        y += row * p.y();
        s_lo = std::min(s_lo, p.x());
        s_hi = std::max(s_hi, p.x());
        resid += p.y() - (a * p.x() + b);
        ++n_in;
      }
      if (n_in > 0 && s_hi - s_lo >= 2.0 * o.band_width_m) {
        const Eigen::Vector2d x = A.ldlt().solve(y);
        a = std::clamp(x(0), -o.max_slope, o.max_slope);
        b = x(1) - a * s_mid;
      } else if (n_in > 0) {
        b += resid / n_in;  // too short to define a direction: keep the hypothesis' slope
      }
    }
    LineCandidate c{a, b, 0, 0.0, {}};
    std::vector<bool> hit(static_cast<std::size_t>(bins), false);
    for (const auto& p : pts) {
      if (std::abs(p.y() - (a * p.x() + b)) > half) continue;
      c.inliers.push_back(p);
      const int bin = std::clamp(static_cast<int>((p.x() - s0) / o.coverage_bin_m), 0, bins - 1);
      hit[static_cast<std::size_t>(bin)] = true;
    }
    c.score = static_cast<int>(c.inliers.size());
    c.coverage = static_cast<double>(std::count(hit.begin(), hit.end(), true)) / bins;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace fleetslam
