#include "core/eval/boundary_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace fleetslam {
namespace {

using Cell = std::pair<int64_t, int64_t>;

// Cells crossed by the polylines within `radius` of `center`.
std::set<Cell> Rasterize(const std::vector<Polyline>& lines, const Eigen::Vector2d& center, const BoundaryMetricsOptions& o) {
  std::set<Cell> cells;
  const double step = 0.5 * o.cell_m;
  for (const auto& line : lines) {
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const Eigen::Vector2d a = line[i], b = line[i + 1];
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
      for (int k = 0; k <= n; ++k) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
        if ((p - center).norm() > o.radius_m) continue;
        cells.insert({static_cast<int64_t>(std::floor(p.x() / o.cell_m)), static_cast<int64_t>(std::floor(p.y() / o.cell_m))});
      }
    }
  }
  return cells;
}

// The cells of `a` that have a cell of `b` within `r` cells.
std::vector<bool> Matched(const std::set<Cell>& a, const std::set<Cell>& b, int r) {
  std::vector<bool> matched;
  matched.reserve(a.size());
  for (const auto& c : a) {
    bool hit = false;
    for (int dx = -r; dx <= r && !hit; ++dx) {
      for (int dy = -r; dy <= r && !hit; ++dy) hit = b.count({c.first + dx, c.second + dy}) > 0;
    }
    matched.push_back(hit);
  }
  return matched;
}

std::size_t Count(const std::vector<bool>& v) { return static_cast<std::size_t>(std::count(v.begin(), v.end(), true)); }

// Adds the cells of one frame to their regions (`regions` laid out as in BoundaryMetrics::regions).
void AddToRegions(const std::set<Cell>& cells, const std::vector<bool>& matched, const Rigid2d& T_world_vehicle,
                  const BoundaryMetricsOptions& o, bool estimated, std::vector<BoundaryRegionMetrics>* regions) {
  const std::size_t bins = regions->size() / 2;
  const Rigid2d T_vehicle_world = T_world_vehicle.inverse();
  std::size_t i = 0;
  for (const auto& c : cells) {
    const Eigen::Vector2d p = T_vehicle_world * Eigen::Vector2d((static_cast<double>(c.first) + 0.5) * o.cell_m,
                                                                (static_cast<double>(c.second) + 0.5) * o.cell_m);
    const auto bin = static_cast<std::size_t>(std::clamp(std::floor((p.x() + o.radius_m) / o.region_length_m), 0.0,
                                                         static_cast<double>(bins - 1)));
    BoundaryRegionMetrics& r = (*regions)[(p.y() >= 0.0 ? 0 : bins) + bin];
    const bool hit = matched[i++];
    if (estimated) {
      ++r.estimated;
      r.estimated_matched += hit ? 1 : 0;
    } else {
      ++r.reference;
      r.reference_matched += hit ? 1 : 0;
    }
  }
}

double F(double p, double r) { return p + r > 0 ? 2 * p * r / (p + r) : 0.0; }

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

}  // namespace

std::vector<std::size_t> RoadsAt(const std::vector<RoadCentreline>& roads, const Eigen::Vector2d& position_m,
                                 double margin_m) {
  std::vector<std::size_t> on;
  for (std::size_t i = 0; i < roads.size(); ++i) {
    const Polyline& c = roads[i].centreline;
    const double reach = 0.5 * roads[i].width_m + margin_m;
    double d = c.size() == 1 ? (c[0] - position_m).norm() : std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k + 1 < c.size() && d > reach; ++k) d = std::min(d, DistanceToSegment(position_m, c[k], c[k + 1]));
    if (roads[i].closed && c.size() > 2 && d > reach) d = std::min(d, DistanceToSegment(position_m, c.back(), c.front()));
    if (d <= reach) on.push_back(i);
  }
  return on;
}

std::vector<Polyline> LinesOfRoads(const std::vector<Polyline>& lines, const std::vector<std::size_t>& line_roads,
                                   const std::vector<std::size_t>& roads) {
  if (line_roads.size() != lines.size()) return lines;
  std::vector<Polyline> out;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (std::find(roads.begin(), roads.end(), line_roads[k]) != roads.end()) out.push_back(lines[k]);
  }
  return out;
}

StatusOr<BoundaryMetrics> EvaluateBoundaries(const std::vector<BoundaryFrame>& frames, const BoundaryMetricsOptions& o) {
  if (frames.empty()) return InvalidArgument("no frames to evaluate");
  if (!(o.cell_m > 0) || !(o.radius_m > 0) || !(o.tolerance_m >= 0) || !(o.region_length_m > 0)) {
    return InvalidArgument("cell_m, radius_m and region_length_m must be > 0, tolerance_m >= 0");
  }
  const int r = static_cast<int>(std::ceil(o.tolerance_m / o.cell_m - 1e-9));
  BoundaryMetrics m;
  const auto bins = static_cast<std::size_t>(std::ceil(2.0 * o.radius_m / o.region_length_m - 1e-9));
  for (bool left : {true, false}) {
    for (std::size_t b = 0; b < bins; ++b) {
      BoundaryRegionMetrics region;
      region.left = left;
      region.x_min_m = -o.radius_m + static_cast<double>(b) * o.region_length_m;
      region.x_max_m = std::min(o.radius_m, region.x_min_m + o.region_length_m);
      m.regions.push_back(region);
    }
  }
  std::size_t est_total = 0, est_matched = 0, ref_total = 0, ref_matched = 0;
  for (const auto& f : frames) {
    ++m.frames;
    const auto est = Rasterize(f.estimated, f.T_world_vehicle.translation(), o);
    const auto ref = Rasterize(f.reference, f.T_world_vehicle.translation(), o);
    const auto est_hits = Matched(est, ref, r), ref_hits = Matched(ref, est, r);
    AddToRegions(est, est_hits, f.T_world_vehicle, o, true, &m.regions);
    AddToRegions(ref, ref_hits, f.T_world_vehicle, o, false, &m.regions);
    const std::size_t em = Count(est_hits), rm = Count(ref_hits);
    est_total += est.size();
    est_matched += em;
    ref_total += ref.size();
    ref_matched += rm;
    if (ref.empty()) {
      if (!est.empty()) ++m.frames_pseudo;
      continue;
    }
    ++m.frames_with_road;
    const double p = est.empty() ? 0.0 : static_cast<double>(em) / static_cast<double>(est.size());
    const double rc = static_cast<double>(rm) / static_cast<double>(ref.size());
    if (F(p, rc) >= o.frame_correct_f) ++m.frames_correct;
  }
  m.precision = est_total ? static_cast<double>(est_matched) / static_cast<double>(est_total) : 0.0;
  m.recall = ref_total ? static_cast<double>(ref_matched) / static_cast<double>(ref_total) : 0.0;
  m.f_score = F(m.precision, m.recall);
  const double denom = static_cast<double>(m.frames_with_road + m.frames_pseudo);
  m.detection_rate = denom > 0 ? static_cast<double>(m.frames_correct) / denom : 0.0;
  // Seed 002 eq. 32-33 over cells: T_P = matched true cells, F_P (seed's name) = missed true cells,
  // F_N (seed's name) = estimated cells with no true cell near.
  const double tp_plus_fp = static_cast<double>(ref_total);
  m.tpr = tp_plus_fp > 0 ? static_cast<double>(ref_matched) / tp_plus_fp : 0.0;
  m.fpr = tp_plus_fp > 0 ? static_cast<double>(est_total - est_matched) / tp_plus_fp : 0.0;
  return m;
}

}  // namespace fleetslam
