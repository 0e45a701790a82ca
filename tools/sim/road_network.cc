#include "tools/sim/road_network.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace fleetslam::sim {
namespace {

// Centreline samples of every road in a hash grid, to ask "is this point on another road's surface?".
class RoadIndex {
 public:
  explicit RoadIndex(const std::vector<Road>& roads) : roads_(roads) {
    for (const Road& r : roads) max_half_width_m_ = std::max(max_half_width_m_, 0.5 * r.width_m);
    cell_m_ = std::max(10.0, max_half_width_m_);
    for (std::size_t i = 0; i < roads.size(); ++i) {
      const Path& c = roads[i].centreline;
      const int n = std::max(1, static_cast<int>(std::ceil(c.length_m() / kSampleM)));
      for (int k = 0; k <= n; ++k) {
        double s = c.length_m() * k / n;
        if (k == n && !roads[i].closed) s = c.length_m() - 1e-9;
        const Eigen::Vector2d p = c.At(s).T_world_vehicle.translation();
        cells_[Key(p)].push_back({p, i});
      }
    }
  }

  // True if `p` lies on the surface of a road other than `self` (more than `margin_m` inside its edge).
  bool OnOtherRoad(const Eigen::Vector2d& p, std::size_t self, double margin_m) const {
    const auto [cx, cy] = Cell(p);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(Pack(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (const Sample& s : it->second) {
          if (s.road == self) continue;
          if ((s.p - p).norm() < 0.5 * roads_[s.road].width_m - margin_m) return true;
        }
      }
    }
    return false;
  }

 private:
  static constexpr double kSampleM = 0.5;
  struct Sample {
    Eigen::Vector2d p;
    std::size_t road;
  };
  std::pair<int64_t, int64_t> Cell(const Eigen::Vector2d& p) const {
    return {static_cast<int64_t>(std::floor(p.x() / cell_m_)), static_cast<int64_t>(std::floor(p.y() / cell_m_))};
  }
  static int64_t Pack(int64_t x, int64_t y) {
    return static_cast<int64_t>((static_cast<uint64_t>(x) << 32) ^ (static_cast<uint64_t>(y) & 0xffffffffu));
  }
  int64_t Key(const Eigen::Vector2d& p) const {
    const auto [x, y] = Cell(p);
    return Pack(x, y);
  }

  const std::vector<Road>& roads_;
  double max_half_width_m_ = 0.0;
  double cell_m_ = 10.0;
  std::unordered_map<int64_t, std::vector<Sample>> cells_;
};

// The runs of `points` that are not on another road; a closed line's first and last runs join up.
std::vector<Polyline> KeepRuns(const std::vector<Eigen::Vector2d>& points, const std::vector<bool>& keep, bool closed) {
  std::vector<Polyline> runs;
  Polyline run;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (keep[i]) {
      run.push_back(points[i]);
      continue;
    }
    if (run.size() >= 2) runs.push_back(run);
    run.clear();
  }
  if (run.size() >= 2) runs.push_back(run);
  const bool wraps = closed && runs.size() >= 2 && keep.front() && keep.back();
  if (wraps) {
    Polyline& last = runs.back();
    last.insert(last.end(), runs.front().begin() + 1, runs.front().end());  // points[0] == points[n-1]
    runs.erase(runs.begin());
  }
  return runs;
}

std::vector<Polyline> SideLines(const std::vector<Road>& roads, const RoadIndex& index, std::size_t i, int side,
                                double outward_m, double step_m) {
  const Road& road = roads[i];
  const double len = road.centreline.length_m();
  const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
  std::vector<Eigen::Vector2d> edge, line;
  std::vector<bool> keep;
  for (int k = 0; k <= n; ++k) {
    double s = len * k / n;
    if (!road.closed && k == n) s = len - 1e-9;
    const Rigid2d T = road.centreline.At(s).T_world_vehicle;
    const Eigen::Vector2d e = T * Eigen::Vector2d(0.0, side * 0.5 * road.width_m);
    keep.push_back(!index.OnOtherRoad(e, i, 0.1));
    line.push_back(T * Eigen::Vector2d(0.0, side * (0.5 * road.width_m + outward_m)));
  }
  return KeepRuns(line, keep, road.closed);
}

}  // namespace

Road StraightRoad(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, double width_m, std::string name) {
  const Eigen::Vector2d d = b_m - a_m;
  Road r;
  r.centreline = Path(Rigid2d(a_m, std::atan2(d.y(), d.x())));
  r.centreline.Straight(d.norm()).SetOpen();
  r.width_m = width_m;
  r.name = std::move(name);
  return r;
}

std::vector<Polyline> RoadBoundaries(const std::vector<Road>& roads, double step_m) {
  const RoadIndex index(roads);
  std::vector<Polyline> out;
  for (std::size_t i = 0; i < roads.size(); ++i) {
    for (int side : {+1, -1}) {
      for (auto& l : SideLines(roads, index, i, side, 0.0, step_m)) out.push_back(std::move(l));
    }
  }
  return out;
}

std::vector<RoadBoundaryLine> RoadBoundaryLines(const std::vector<Road>& roads, double step_m) {
  const RoadIndex index(roads);
  std::vector<RoadBoundaryLine> out;
  for (std::size_t i = 0; i < roads.size(); ++i) {
    for (int side : {+1, -1}) {
      // Both are cut by where the edge runs over another road, so they split into the same runs.
      auto edges = SideLines(roads, index, i, side, 0.0, step_m);
      auto physical = SideLines(roads, index, i, side, roads[i].BoundarySetback(side), step_m);
      for (std::size_t k = 0; k < edges.size() && k < physical.size(); ++k) {
        out.push_back({std::move(physical[k]), std::move(edges[k]), i, side});
      }
    }
  }
  return out;
}

std::vector<Polyline> RoadSideLines(const std::vector<Road>& roads, std::size_t i, int side, double outward_m,
                                    double step_m) {
  const RoadIndex index(roads);
  return SideLines(roads, index, i, side, outward_m, step_m);
}

Polyline SamplePath(const Path& path, double step_m) {
  Polyline out;
  const double len = path.length_m();
  const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
  for (int k = 0; k <= n; ++k) {
    const double s = k == n ? len - 1e-9 : len * k / n;
    out.push_back(path.At(s).T_world_vehicle.translation());
  }
  return out;
}

void PlaceAlong(const Polyline& line, double spacing_m, double phase_m,
                const std::function<void(const Eigen::Vector2d&, const Eigen::Vector2d&)>& place) {
  double next = phase_m, travelled = 0.0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d a = line[i], b = line[i + 1];
    const double len = (b - a).norm();
    if (len < 1e-9) continue;
    const Eigen::Vector2d t = (b - a) / len;
    while (next <= travelled + len) {
      place(a + (next - travelled) * t, t);
      next += spacing_m;
    }
    travelled += len;
  }
}

}  // namespace fleetslam::sim
