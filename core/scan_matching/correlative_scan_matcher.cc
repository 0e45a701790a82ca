#include "core/scan_matching/correlative_scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace fleetslam {

using scan_matching_internal::Candidate;
using scan_matching_internal::DiscreteScan;
using scan_matching_internal::MaxPoolGrid;
using scan_matching_internal::ScanWeights;
using scan_matching_internal::ScoreCandidate;
using scan_matching_internal::SearchSpace;

namespace {

// log(0) guard of the covariance's likelihood; below any probability a log-odds grid clamped at -4 holds.
constexpr float kMinLikelihood = 1e-3f;

}  // namespace

bool CorrelativeScanMatcherOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!non_negative(linear_search_window_m)) return fail("linear_search_window_m: must be finite and >= 0");
  if (!(non_negative(angular_search_window_rad) && angular_search_window_rad <= kPi)) {
    return fail("angular_search_window_rad: must be in [0, pi]");
  }
  if (!(std::isfinite(coarse_resolution_m) && coarse_resolution_m > 0.0)) {
    return fail("coarse_resolution_m: must be finite and > 0");
  }
  if (!non_negative(translation_delta_cost_weight)) return fail("translation_delta_cost_weight: must be finite and >= 0");
  if (!non_negative(rotation_delta_cost_weight)) return fail("rotation_delta_cost_weight: must be finite and >= 0");
  if (covariance_half_width_cells < 1) return fail("covariance_half_width_cells: must be >= 1");
  if (covariance_half_width_angle_steps < 1) return fail("covariance_half_width_angle_steps: must be >= 1");
  return true;
}

CorrelativeScanMatcher::CorrelativeScanMatcher(const ScanMatchGrid& grid, const CorrelativeScanMatcherOptions& options)
    : options_(options),
      geometry_(grid),
      coarse_cells_(std::max(1, static_cast<int>(std::lround(options.coarse_resolution_m / grid.resolution_m())))),
      fine_(grid, 1),
      log_likelihood_(grid, 1) {
  if (coarse_cells_ > 1) coarse_ = std::make_unique<MaxPoolGrid>(grid, coarse_cells_);
  log_likelihood_.MapValues([](float p) { return std::log(std::max(p, kMinLikelihood)); });
  prior_.translation_weight = options.translation_delta_cost_weight;
  prior_.rotation_weight = options.rotation_delta_cost_weight;
}

StatusOr<std::unique_ptr<CorrelativeScanMatcher>> CorrelativeScanMatcher::Create(
    const ScanMatchGrid& grid, const CorrelativeScanMatcherOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("correlative scan matcher options: " + error);
  return std::unique_ptr<CorrelativeScanMatcher>(new CorrelativeScanMatcher(grid, options));
}

std::size_t CorrelativeScanMatcher::MemoryBytes() const {
  return fine_.MemoryBytes() + log_likelihood_.MemoryBytes() + (coarse_ ? coarse_->MemoryBytes() : 0);
}

StatusOr<CorrelativeScanMatcher::Search> CorrelativeScanMatcher::PrepareSearch(const ScanPointCloud& scan,
                                                                               const Rigid2d& initial_T_grid_scan) const {
  FLEETSLAM_RETURN_IF_ERROR(ValidateScan(scan));
  FLEETSLAM_RETURN_IF_ERROR(ValidatePose(initial_T_grid_scan, "initial_T_grid_scan"));
  Search search;
  search.space = scan_matching_internal::MakeSearchSpace(geometry_.resolution_m, MaxRange(scan),
                                                         options_.linear_search_window_m, options_.angular_search_window_rad);
  search.scans = scan_matching_internal::DiscretizeAllAngles(geometry_, scan, initial_T_grid_scan, search.space);
  return search;
}

CorrelativeMatch CorrelativeScanMatcher::ToMatch(const ScanPointCloud& scan, const Rigid2d& initial_T_grid_scan,
                                                 const SearchSpace& space, const Candidate& best) const {
  CorrelativeMatch match;
  match.T_grid_scan = scan_matching_internal::CandidatePose(initial_T_grid_scan, space, best);
  match.score = best.score;
  match.covariance = Covariance(scan, initial_T_grid_scan, space, best);
  return match;
}

StatusOr<CorrelativeMatch> CorrelativeScanMatcher::Match(const ScanPointCloud& scan,
                                                         const Rigid2d& initial_T_grid_scan) const {
  auto search = PrepareSearch(scan, initial_T_grid_scan);
  if (!search.ok()) return search.status();
  const SearchSpace& space = search->space;
  const std::vector<DiscreteScan>& scans = search->scans;
  const ScanWeights weights(scan);
  const int n = space.linear_cells;
  const int f = coarse_cells_;
  const MaxPoolGrid& coarse = coarse_ ? *coarse_ : fine_;

  // Level 1: one bound per yaw and block of f x f fine offsets, [cx, cx + f) x [cy, cy + f) clipped to the window.
  std::vector<Candidate> blocks;
  blocks.reserve(scans.size() * static_cast<std::size_t>((2 * n / f + 1) * (2 * n / f + 1)));
  for (int a = -space.angle_steps; a <= space.angle_steps; ++a) {
    const DiscreteScan& d = scans[static_cast<std::size_t>(a + space.angle_steps)];
    for (int cy = -n; cy <= n; cy += f) {
      for (int cx = -n; cx <= n; cx += f) {
        Candidate c{a, cx, cy, ScoreCandidate(coarse, d, weights, cx, cy)};
        if (prior_.enabled()) {
          // The largest prior factor of the block: at its offset nearest the guess.
          const int nx = std::clamp(0, cx, std::min(cx + f - 1, n));
          const int ny = std::clamp(0, cy, std::min(cy + f - 1, n));
          c.score *= prior_.Factor(space, a, nx, ny);
        }
        blocks.push_back(c);
      }
    }
  }
  std::sort(blocks.begin(), blocks.end(), scan_matching_internal::IsBetter);

  // Level 2: refine blocks best first; a block whose bound is below the best fine score cannot hold a better
  // candidate, nor can any block after it. Equal bounds are refined, so ties resolve as in the full search.
  Candidate best;
  bool found = false;
  int64_t scored = static_cast<int64_t>(blocks.size());
  for (const Candidate& block : blocks) {
    if (found && block.score < best.score) break;
    const DiscreteScan& d = scans[static_cast<std::size_t>(block.a + space.angle_steps)];
    for (int dy = block.dy; dy <= std::min(block.dy + f - 1, n); ++dy) {
      for (int dx = block.dx; dx <= std::min(block.dx + f - 1, n); ++dx) {
        Candidate c{block.a, dx, dy, ScoreCandidate(fine_, d, weights, dx, dy)};
        if (prior_.enabled()) c.score *= prior_.Factor(space, block.a, dx, dy);
        ++scored;
        if (!found || scan_matching_internal::IsBetter(c, best)) best = c;
        found = true;
      }
    }
  }

  CorrelativeMatch match = ToMatch(scan, initial_T_grid_scan, space, best);
  match.candidates_scored = scored;
  return match;
}

StatusOr<CorrelativeMatch> CorrelativeScanMatcher::MatchExhaustive(const ScanPointCloud& scan,
                                                                   const Rigid2d& initial_T_grid_scan) const {
  auto search = PrepareSearch(scan, initial_T_grid_scan);
  if (!search.ok()) return search.status();
  const SearchSpace& space = search->space;
  const Candidate best = scan_matching_internal::ExhaustiveSearch(fine_, search->scans, ScanWeights(scan), space, prior_);
  CorrelativeMatch match = ToMatch(scan, initial_T_grid_scan, space, best);
  match.candidates_scored = static_cast<int64_t>(2 * space.angle_steps + 1) * (2 * space.linear_cells + 1) *
                            (2 * space.linear_cells + 1);
  return match;
}

Eigen::Matrix3d CorrelativeScanMatcher::Covariance(const ScanPointCloud& scan, const Rigid2d& initial_T_grid_scan,
                                                   const SearchSpace& space, const Candidate& best) const {
  // Without an angular search, sample yaw at the step the range would give, so the yaw still gets a variance.
  const double step = space.angular_step_rad > 0.0
                          ? space.angular_step_rad
                          : scan_matching_internal::MakeSearchSpace(space.resolution_m, MaxRange(scan), 0.0, kPi)
                                .angular_step_rad;
  const double res = space.resolution_m;
  const int kt = options_.covariance_half_width_cells;
  const int ka = options_.covariance_half_width_angle_steps;
  const ScanWeights weights(scan);
  const double sum_weights = 1.0 / weights.inverse_sum;

  struct Sample {
    Eigen::Vector3d x;  // offset from the optimum [m, m, rad]
    double log_p;
  };
  std::vector<Sample> samples;
  samples.reserve(static_cast<std::size_t>((2 * ka + 1) * (2 * kt + 1) * (2 * kt + 1)));
  double max_log_p = -INFINITY;
  const double best_yaw_offset = best.a * space.angular_step_rad;
  for (int i = -ka; i <= ka; ++i) {
    const double yaw_offset = best_yaw_offset + i * step;
    const DiscreteScan d = scan_matching_internal::DiscretizeScan(geometry_, scan, initial_T_grid_scan, yaw_offset);
    for (int k = -kt; k <= kt; ++k) {
      for (int j = -kt; j <= kt; ++j) {
        const int dx = best.dx + j;
        const int dy = best.dy + k;
        // sum_j w_j log P_j, plus the log of the prior factor.
        double log_p = ScoreCandidate(log_likelihood_, d, weights, dx, dy) * sum_weights;
        log_p -= prior_.translation_weight * res * res * (static_cast<double>(dx) * dx + static_cast<double>(dy) * dy) +
                 prior_.rotation_weight * yaw_offset * yaw_offset;
        samples.push_back({Eigen::Vector3d(j * res, k * res, i * step), log_p});
        max_log_p = std::max(max_log_p, log_p);
      }
    }
  }
  // Olson 2009: s = sum p_i, u = sum p_i x_i, K = sum p_i x_i x_i^T, Sigma = K / s - u u^T / s^2.
  double s = 0.0;
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();
  for (const Sample& sample : samples) {
    const double p = std::exp(sample.log_p - max_log_p);  // relative to the best: no underflow of all terms
    s += p;
    u += p * sample.x;
    K += p * sample.x * sample.x.transpose();
  }
  Eigen::Matrix3d covariance = K / s - (u * u.transpose()) / (s * s);
  // The quantisation of the search: a uniform error over one cell and one angular step.
  covariance += Eigen::Vector3d(res * res, res * res, step * step).asDiagonal() * (1.0 / 12.0);
  return 0.5 * (covariance + covariance.transpose());
}

}  // namespace fleetslam
