#include "core/merging/map_merge_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <utility>

#include "core/common/math.h"
#include "core/common/option_checks.h"
#include "core/merging/submap_points.h"

namespace fleetslam {
namespace {

ScanPointCloud ToScan(const std::vector<Eigen::Vector2d>& points_m) {
  ScanPointCloud scan;
  scan.points_scan_m = points_m;
  return scan;
}

// Covariance of T_map_frame = T_map_target * T * T_frame_query^-1 from that of T = T_target_query, [x, y, yaw]:
// first order, with the Jacobian by central differences.
Eigen::Matrix3d PropagateCovariance(const MergeCandidate& c, const Eigen::Matrix3d& covariance_target_query) {
  auto f = [&](const Eigen::Vector3d& delta) {
    const Rigid2d& T = c.T_target_query_csm;
    const Rigid2d perturbed(T.translation() + delta.head<2>(), T.yaw_rad() + delta.z());
    const Rigid2d frame = c.ImpliedFrame(perturbed);
    return Eigen::Vector3d(frame.x_m(), frame.y_m(), frame.yaw_rad());
  };
  Eigen::Matrix3d J;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k] = h;
    Eigen::Vector3d diff = f(d) - f(-d);
    diff.z() = NormalizeAngle(diff.z());
    J.col(k) = diff / (2.0 * h);
  }
  return J * covariance_target_query * J.transpose();
}

}  // namespace

bool MapMergeSearchOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .InOpen("min_occupied_probability", min_occupied_probability, 0.5, 1.0)
      .Positive("query_voxel_m", query_voxel_m)
      .AtLeast("max_query_points", max_query_points, 3)
      .AtLeast("min_query_points", min_query_points, 3)
      .Member("search", search)
      .NonNegative("refinement_smoothing_sigma_m", refinement_smoothing_sigma_m)
      .Member("refinement", refinement)
      .InClosed("min_refined_probability", min_refined_probability, 0.0, 1.0)
      .Member("icp", icp)
      .InClosed("min_inlier_fraction", min_inlier_fraction, 0.0, 1.0)
      .NonNegative("max_icp_csm_translation_m", max_icp_csm_translation_m)
      .NonNegative("max_icp_csm_rotation_rad", max_icp_csm_rotation_rad)
      .Member("consistency", consistency)
      .AtLeast("max_cached_targets", max_cached_targets, 1)
      .ok();
}

StatusOr<std::unique_ptr<MapMergeSearch>> MapMergeSearch::Create(const MapMergeSearchOptions& options) {
  if (std::string e; !options.IsValid(&e)) return InvalidArgument("map merge search: " + e);
  auto refinement = CeresScanMatcher::Create(options.refinement);
  if (!refinement.ok()) return refinement.status();
  return std::unique_ptr<MapMergeSearch>(new MapMergeSearch(options, std::move(refinement).value()));
}

MapMergeSearch::MapMergeSearch(const MapMergeSearchOptions& options, std::unique_ptr<CeresScanMatcher> refinement)
    : options_(options), refinement_(std::move(refinement)) {}

const MapMergeSearch::Target* MapMergeSearch::TargetFor(const MergeTargetSubmap& target) {
  const std::pair<std::string, int> key(target.vehicle_id, target.submap->index());
  for (auto it = targets_.begin(); it != targets_.end(); ++it) {
    if (it->first == key) {
      targets_.splice(targets_.begin(), targets_, it);
      return targets_.front().second.get();
    }
  }
  const ProbabilityGrid& grid = target.submap->grid();
  auto search_grid = ScanMatchGrid::FromProbabilityGrid(grid, std::nullopt, ScanMatchGridOptions{});
  ScanMatchGridOptions smoothed;
  smoothed.smoothing_sigma_m = options_.refinement_smoothing_sigma_m;
  auto refinement_grid = ScanMatchGrid::FromProbabilityGrid(grid, std::nullopt, smoothed);
  if (!search_grid.ok() || !refinement_grid.ok()) return nullptr;
  auto search = FastCorrelativeScanMatcher::Create(*search_grid, options_.search);
  if (!search.ok()) return nullptr;
  auto entry = std::make_unique<Target>(Target{std::move(search).value(), std::move(refinement_grid).value(),
                                               OccupiedCellCenters(grid, options_.min_occupied_probability)});
  targets_.emplace_front(key, std::move(entry));
  if (static_cast<int>(targets_.size()) > options_.max_cached_targets) targets_.pop_back();
  return targets_.front().second.get();
}

StatusOr<MergeAttempt> MapMergeSearch::Attempt(const MergeQuerySubmap& query,
                                               const std::vector<MergeTargetSubmap>& targets,
                                               const std::map<int, Rigid2d>& T_frame_submaps) {
  if (!query.submap) return InvalidArgument("map merge search: the query has no submap");
  const auto start = std::chrono::steady_clock::now();
  MergeAttempt attempt;
  attempt.query_submap_index = query.submap->index();
  const std::vector<Eigen::Vector2d> query_points = DecimatePoints(
      OccupiedCellCenters(query.submap->grid(), options_.min_occupied_probability), options_.query_voxel_m,
      options_.max_query_points);
  auto finish = [&]() {
    attempt.compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return attempt;
  };
  if (query_points.size() < options_.min_query_points) {
    attempt.rejection = "the query submap has " + std::to_string(query_points.size()) + " occupied points (< " +
                        std::to_string(options_.min_query_points) + ")";
    return finish();
  }
  const ScanPointCloud scan = ToScan(query_points);
  double best_rejected_score = -1.0;
  for (const MergeTargetSubmap& target : targets) {
    if (!target.submap) continue;
    const Target* t = TargetFor(target);
    if (t == nullptr) continue;
    ++attempt.targets_searched;
    auto found = t->search->MatchFullGrid(scan);
    if (!found.ok()) return found.status();
    if (!found->has_value()) continue;
    ++attempt.targets_matched;
    const FastCorrelativeMatch& coarse = **found;
    auto reject = [&](const std::string& why) {
      if (coarse.score > best_rejected_score) {
        best_rejected_score = coarse.score;
        attempt.rejection = why + " (target " + target.vehicle_id + " submap " +
                            std::to_string(target.submap->index()) + ", search score " + std::to_string(coarse.score) + ")";
      }
    };
    if (attempt.candidate && coarse.score <= attempt.candidate->search_score) continue;
    auto refined = refinement_->Match(t->refinement_grid, scan, coarse.T_grid_scan);
    if (!refined.ok()) return refined.status();
    if (refined->mean_probability < options_.min_refined_probability) {
      reject("CSM refinement's mean probability " + std::to_string(refined->mean_probability) + " < " +
             std::to_string(options_.min_refined_probability));
      continue;
    }
    auto icp = AlignIcp2d(query_points, t->points_m, coarse.T_grid_scan, options_.icp);
    if (!icp.ok()) {
      reject("ICP: " + icp.status().message());
      continue;
    }
    if (icp->inlier_fraction < options_.min_inlier_fraction) {
      reject("ICP overlap " + std::to_string(icp->inlier_fraction) + " < " + std::to_string(options_.min_inlier_fraction));
      continue;
    }
    const Rigid2d disagreement = icp->T_target_source.inverse() * refined->T_grid_scan;
    if (disagreement.translation().norm() > options_.max_icp_csm_translation_m ||
        std::abs(disagreement.yaw_rad()) > options_.max_icp_csm_rotation_rad) {
      reject("ICP and CSM disagree by " + std::to_string(disagreement.translation().norm()) + " m / " +
             std::to_string(std::abs(disagreement.yaw_rad()) * 180.0 / kPi) + " deg");
      continue;
    }
    MergeCandidate c;
    c.query_submap_index = query.submap->index();
    c.T_frame_query = query.T_frame_submap;
    c.target_vehicle_id = target.vehicle_id;
    c.target_submap_index = target.submap->index();
    c.T_map_target = target.T_world_submap;
    c.T_target_query_search = coarse.T_grid_scan;
    c.T_target_query_icp = icp->T_target_source;
    c.T_target_query_csm = refined->T_grid_scan;
    c.search_score = coarse.score;
    c.refined_probability = refined->mean_probability;
    c.icp_inlier_fraction = icp->inlier_fraction;
    c.T_map_frame = c.ImpliedFrame(c.T_target_query_csm);
    c.covariance = PropagateCovariance(c, refined->covariance);
    attempt.candidate = c;
  }
  if (attempt.candidate) {
    attempt.rejection.clear();
    Refresh(targets, T_frame_submaps);
    candidates_.push_back(*attempt.candidate);
    if (!decision_) Decide();
  } else if (attempt.rejection.empty()) {
    attempt.rejection = attempt.targets_searched == 0 ? "no target submap to search"
                                                      : "no target scored >= " + std::to_string(options_.search.min_score);
  }
  return finish();
}

void MapMergeSearch::Refresh(const std::vector<MergeTargetSubmap>& targets,
                             const std::map<int, Rigid2d>& T_frame_submaps) {
  std::map<std::pair<std::string, int>, Rigid2d> T_map_target_now;
  for (const MergeTargetSubmap& t : targets) T_map_target_now[{t.vehicle_id, t.submap->index()}] = t.T_world_submap;
  for (MergeCandidate& c : candidates_) {
    const auto target = T_map_target_now.find({c.target_vehicle_id, c.target_submap_index});
    if (target != T_map_target_now.end()) c.T_map_target = target->second;
    const auto query = T_frame_submaps.find(c.query_submap_index);
    if (query != T_frame_submaps.end()) c.T_frame_query = query->second;
    // The covariance stays the one propagated at the match: the poses move by small corrections.
    c.T_map_frame = c.ImpliedFrame(c.T_target_query_csm);
  }
}

void MapMergeSearch::Decide() {
  // Hypotheses as loop closures of the query submap (in the vehicle's frame) to one "grid", the map frame:
  // ConsistentLoopClosures then compares the implied T_frame_map of every pair.
  std::vector<LoopClosureHypothesis> hypotheses;
  hypotheses.reserve(candidates_.size());
  for (const MergeCandidate& c : candidates_) {
    hypotheses.push_back({c.T_frame_query, c.T_map_target * c.T_target_query_csm});
  }
  auto consistent = ConsistentLoopClosures(hypotheses, options_.consistency);
  if (!consistent.ok() || consistent->size() < options_.consistency.min_consistent) return;
  // Independent evidence: at least min_consistent query submaps that share no scan.
  std::set<int> queries;
  for (std::size_t i : *consistent) queries.insert(candidates_[i].query_submap_index);
  std::vector<int> independent;
  for (int q : queries) {
    if (independent.empty() || q - independent.back() >= 2) independent.push_back(q);
  }
  if (independent.size() < options_.consistency.min_consistent) return;
  MergeDecision decision;
  for (std::size_t i : *consistent) decision.agreeing.push_back(candidates_[i]);
  // The best-scoring member places the frame.
  std::stable_sort(decision.agreeing.begin(), decision.agreeing.end(),
                   [](const MergeCandidate& a, const MergeCandidate& b) { return a.search_score > b.search_score; });
  decision.T_map_frame = decision.agreeing.front().T_map_frame;
  decision.covariance = decision.agreeing.front().covariance;
  decision_ = std::move(decision);
}

}  // namespace fleetslam
