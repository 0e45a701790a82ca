#include "core/radar/ego_velocity.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace fleetslam {
namespace {

// Row of the linear model r_dot = a . (v_x, v_y, w) (seed 003 eq. 4.14 with eq. 3.14-3.15).
Eigen::Vector3d ModelRow(const DopplerObservation& o) {
  const Eigen::Vector2d& u = o.direction_vehicle;
  const Eigen::Vector2d& r = o.sensor_position_vehicle_m;
  return -Eigen::Vector3d(u.x(), u.y(), u.y() * r.x() - u.x() * r.y());
}

// The estimation problem reduced to K parameters: rows a_i, right-hand sides b_i, weights 1/sigma^2.
template <int K>
struct Problem {
  using Vec = Eigen::Matrix<double, K, 1>;
  using Mat = Eigen::Matrix<double, K, K>;
  std::vector<Vec> a;
  std::vector<double> b, w;
  std::array<int, K> columns;  // which of (v_x, v_y, w) each parameter is

  double Residual(size_t i, const Vec& x) const { return b[i] - a[i].dot(x); }
};

template <int K>
Problem<K> MakeProblem(const std::vector<DopplerObservation>& obs, const EgoVelocityOptions& options,
                       const std::array<int, K>& columns) {
  Problem<K> p;
  p.columns = columns;
  p.a.resize(obs.size());
  p.b.resize(obs.size());
  p.w.resize(obs.size());
  for (size_t i = 0; i < obs.size(); ++i) {
    const Eigen::Vector3d row = ModelRow(obs[i]);
    for (int k = 0; k < K; ++k) p.a[i](k) = row(columns[k]);
    p.b[i] = obs[i].range_rate_mps;
    if (options.model == EgoMotionModel::kTranslationOnly) p.b[i] -= row(2) * options.known_yaw_rate_radps;
    p.w[i] = 1.0 / (obs[i].stddev_mps * obs[i].stddev_mps);
  }
  return p;
}

template <int K>
double Cost(const Problem<K>& p, const typename Problem<K>::Vec& x, const EgoVelocityOptions& o, int* inliers) {
  const double t2 = o.inlier_threshold_mps * o.inlier_threshold_mps;
  double cost = 0.0;
  *inliers = 0;
  for (size_t i = 0; i < p.b.size(); ++i) {
    const double r2 = std::pow(p.Residual(i, x), 2);
    if (r2 <= t2) ++*inliers;
    cost += o.scoring == EgoVelocityOptions::Scoring::kMsac ? std::min(r2, t2) : (r2 <= t2 ? 0.0 : t2);
  }
  return cost;
}

// Weighted least squares on the observations with |residual(x)| <= threshold.
template <int K>
bool SolveInliers(const Problem<K>& p, double threshold, typename Problem<K>::Vec* x,
                  typename Problem<K>::Mat* information, std::vector<uint8_t>* mask) {
  typename Problem<K>::Mat ata = Problem<K>::Mat::Zero();
  typename Problem<K>::Vec atb = Problem<K>::Vec::Zero();
  for (size_t i = 0; i < p.b.size(); ++i) {
    (*mask)[i] = std::abs(p.Residual(i, *x)) <= threshold;
    if (!(*mask)[i]) continue;
    ata += p.w[i] * p.a[i] * p.a[i].transpose();
    atb += p.w[i] * p.b[i] * p.a[i];
  }
  Eigen::LDLT<typename Problem<K>::Mat> ldlt(ata);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return false;
  *x = ldlt.solve(atb);
  *information = ata;
  return true;
}

// FAILED_PRECONDITION naming the parameter when `information` gives it a standard deviation above its limit.
template <int K>
Status CheckObservable(const Problem<K>& p, const Eigen::Matrix<double, K, K>& information,
                       const EgoVelocityOptions& o, double scale) {
  Eigen::LDLT<Eigen::Matrix<double, K, K>> ldlt(information);
  const bool singular = ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * information.norm());
  const Eigen::Matrix<double, K, K> cov =
      singular ? Eigen::Matrix<double, K, K>::Zero().eval() : (ldlt.solve(Eigen::Matrix<double, K, K>::Identity()) * scale).eval();
  for (int k = 0; k < K; ++k) {
    const bool is_yaw = p.columns[k] == 2;
    const double limit = is_yaw ? o.max_yaw_rate_stddev_radps : o.max_velocity_stddev_mps;
    const double sigma = singular ? std::numeric_limits<double>::infinity() : std::sqrt(cov(k, k));
    if (!(sigma <= limit)) {
      return FailedPrecondition(std::string("ego velocity: ") + (is_yaw ? "yaw rate" : "velocity") +
                                " not observable from this cycle's geometry (stddev " + std::to_string(sigma) +
                                " > " + std::to_string(limit) + ")");
    }
  }
  return Status::Ok();
}

template <int K>
StatusOr<EgoVelocityEstimate> Estimate(const Problem<K>& p, const EgoVelocityOptions& o,
                                       std::vector<uint8_t>* is_inlier) {
  using Vec = typename Problem<K>::Vec;
  using Mat = typename Problem<K>::Mat;
  const int n = static_cast<int>(p.b.size());
  {
    // Geometry check first: not observable even if every observation were static.
    Mat all = Mat::Zero();
    for (int i = 0; i < n; ++i) all += p.w[i] * p.a[i] * p.a[i].transpose();
    FLEETSLAM_RETURN_IF_ERROR(CheckObservable(p, all, o, 1.0));
  }
  std::mt19937 rng(o.random_seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  Vec best = Vec::Zero();
  double best_cost = std::numeric_limits<double>::infinity();
  int best_inliers = 0, iterations = 0, needed = o.max_iterations;
  for (; iterations < needed; ++iterations) {
    std::array<int, K> sample;
    for (int k = 0; k < K; ++k) {
      do { sample[k] = pick(rng); } while (std::find(sample.begin(), sample.begin() + k, sample[k]) != sample.begin() + k);
    }
    Mat a;
    Vec b;
    for (int k = 0; k < K; ++k) { a.row(k) = p.a[sample[k]].transpose(); b(k) = p.b[sample[k]]; }
    Mat a_inv;
    bool invertible = false;
    a.computeInverseWithCheck(a_inv, invertible, 1e-6);
    if (!invertible) continue;
    const Vec x = a_inv * b;
    int inliers = 0;
    const double cost = Cost(p, x, o, &inliers);
    if (cost < best_cost) {
      best_cost = cost;
      best = x;
      best_inliers = inliers;
      // Adaptive number of samples for the observed inlier fraction.
      const double all_inlier = std::pow(static_cast<double>(inliers) / n, K);
      if (all_inlier >= 1.0 - 1e-12) {
        needed = iterations + 1;
      } else if (all_inlier > 0.0) {
        const double m = std::log(1.0 - o.confidence) / std::log(1.0 - all_inlier);
        needed = std::min(o.max_iterations, static_cast<int>(std::ceil(m)));
      }
    }
  }
  const int min_inliers = std::max({o.min_inliers, K + 1, static_cast<int>(std::ceil(o.min_inlier_fraction * n))});
  if (best_inliers < min_inliers) {
    return FailedPrecondition("ego velocity: no consensus (" + std::to_string(best_inliers) + " of " +
                              std::to_string(n) + " observations agree, need " + std::to_string(min_inliers) + ")");
  }
  // The cycle's Doppler noise from the consensus solution: robust scale of the residuals short of gross outliers.
  std::vector<double> abs_residuals;
  abs_residuals.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double r = std::abs(p.Residual(i, best));
    if (r < 3.0 * o.inlier_threshold_mps) abs_residuals.push_back(r);
  }
  std::nth_element(abs_residuals.begin(), abs_residuals.begin() + abs_residuals.size() / 2, abs_residuals.end());
  const double sigma = 1.4826 * abs_residuals[abs_residuals.size() / 2];  // non-empty: best_inliers >= K + 1
  const double threshold = std::clamp(o.static_threshold_sigmas * sigma, o.inlier_threshold_mps,
                                      std::max(o.inlier_threshold_mps, o.max_static_threshold_mps));
  std::vector<uint8_t> mask(n, 0);
  Vec x = best;
  Mat information = Mat::Zero();
  for (int pass = 0; pass <= o.refinement_passes; ++pass) {
    const std::vector<uint8_t> previous = mask;
    if (!SolveInliers(p, threshold, &x, &information, &mask)) return FailedPrecondition("ego velocity: singular inlier set");
    if (mask == previous) break;  // converged: x is the least-squares solution of exactly these inliers
  }
  int inliers = 0;
  double chi2 = 0.0, rss = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!mask[i]) continue;
    ++inliers;
    const double r = p.Residual(i, x);
    chi2 += p.w[i] * r * r;
    rss += r * r;
  }
  if (inliers < min_inliers) return FailedPrecondition("ego velocity: inlier set shrank below the minimum");
  const Mat cov_k = information.inverse() * std::max(1.0, chi2 / std::max(1, inliers - K));
  EgoVelocityEstimate est;
  est.model = o.model;
  Eigen::Vector3d full(0.0, 0.0, o.model == EgoMotionModel::kTranslationOnly ? o.known_yaw_rate_radps : 0.0);
  for (int k = 0; k < K; ++k) {
    full(p.columns[k]) = x(k);
    for (int l = 0; l < K; ++l) est.covariance(p.columns[k], p.columns[l]) = cov_k(k, l);
  }
  FLEETSLAM_RETURN_IF_ERROR(CheckObservable(p, information, o, std::max(1.0, chi2 / std::max(1, inliers - K))));
  for (int k = 0; k < K; ++k) {
    const int col = p.columns[k];
    const double sys = col == 2 ? o.systematic_yaw_rate_stddev_radps : o.systematic_velocity_stddev_mps;
    est.covariance(col, col) += sys * sys;
  }
  est.velocity.velocity_vehicle_mps = full.head<2>();
  est.velocity.yaw_rate_radps = full(2);
  est.num_observations = n;
  est.num_inliers = inliers;
  est.residual_rms_mps = std::sqrt(rss / inliers);
  est.residual_sigma_mps = sigma;
  est.static_threshold_mps = threshold;
  est.iterations = iterations;
  if (is_inlier) *is_inlier = std::move(mask);
  return est;
}

}  // namespace

const char* EgoMotionModelName(EgoMotionModel model) {
  switch (model) {
    case EgoMotionModel::kFull: return "full";
    case EgoMotionModel::kNoSideSlip: return "no_side_slip";
    case EgoMotionModel::kTranslationOnly: return "translation_only";
  }
  return "unknown";
}

bool EgoVelocityOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) { if (error) *error = m; return false; };
  if (!(inlier_threshold_mps > 0.0)) return fail("inlier_threshold_mps: must be > 0");
  if (max_iterations < 1) return fail("max_iterations: must be >= 1");
  if (!(confidence > 0.0 && confidence < 1.0)) return fail("confidence: must be in (0, 1)");
  if (min_inliers < 1) return fail("min_inliers: must be >= 1");
  if (!(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0)) return fail("min_inlier_fraction: must be in [0, 1]");
  if (refinement_passes < 0) return fail("refinement_passes: must be >= 0");
  if (!(max_velocity_stddev_mps > 0.0)) return fail("max_velocity_stddev_mps: must be > 0");
  if (!(max_yaw_rate_stddev_radps > 0.0)) return fail("max_yaw_rate_stddev_radps: must be > 0");
  if (!(systematic_velocity_stddev_mps >= 0.0)) return fail("systematic_velocity_stddev_mps: must be >= 0");
  if (!(systematic_yaw_rate_stddev_radps >= 0.0)) return fail("systematic_yaw_rate_stddev_radps: must be >= 0");
  if (!(static_threshold_sigmas >= 0.0)) return fail("static_threshold_sigmas: must be >= 0");
  if (!(max_static_threshold_mps > 0.0)) return fail("max_static_threshold_mps: must be > 0");
  if (!std::isfinite(known_yaw_rate_radps)) return fail("known_yaw_rate_radps: must be finite");
  return true;
}

StatusOr<EgoVelocityEstimate> EstimateEgoVelocity(const std::vector<DopplerObservation>& observations,
                                                  const EgoVelocityOptions& options,
                                                  std::vector<uint8_t>* is_inlier) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgument("ego_velocity options: " + error);
  for (const DopplerObservation& o : observations) {
    if (!o.direction_vehicle.allFinite() || !o.sensor_position_vehicle_m.allFinite() ||
        !std::isfinite(o.range_rate_mps) || !(o.stddev_mps > 0.0)) {
      return InvalidArgument("ego velocity: observation with non-finite geometry or stddev <= 0");
    }
  }
  const int needed = std::max(options.min_inliers, 4);
  if (static_cast<int>(observations.size()) < needed) {
    return FailedPrecondition("ego velocity: " + std::to_string(observations.size()) +
                              " observations with range rate, need at least " + std::to_string(needed));
  }
  switch (options.model) {
    case EgoMotionModel::kFull:
      return Estimate(MakeProblem<3>(observations, options, {0, 1, 2}), options, is_inlier);
    case EgoMotionModel::kNoSideSlip:
      return Estimate(MakeProblem<2>(observations, options, {0, 2}), options, is_inlier);
    case EgoMotionModel::kTranslationOnly:
      return Estimate(MakeProblem<2>(observations, options, {0, 1}), options, is_inlier);
  }
  return InvalidArgument("ego velocity: unknown model");
}

}  // namespace fleetslam
