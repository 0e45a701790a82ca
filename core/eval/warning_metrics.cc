#include "core/eval/warning_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/common/option_checks.h"
#include "core/eval/trajectory_metrics.h"

namespace fleetslam {
namespace {

constexpr double kPathStepM = 0.5;        // spacing of the ego's future path's points
constexpr double kVelocityHalfStepS = 0.05;  // velocities by central differences over +-this

double Seconds(int64_t ns) { return 1e-9 * static_cast<double>(ns); }

// The ego's future path: a polyline with the arc length at each point.
struct LanePath {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> s_m;

  void Add(const Eigen::Vector2d& p) {
    s_m.push_back(points.empty() ? 0.0 : s_m.back() + (p - points.back()).norm());
    points.push_back(p);
  }
  double length_m() const { return s_m.back(); }

  // (s, l) of `p` and the unit tangent there; before the start and beyond the end the path runs straight on.
  Eigen::Vector2d Project(const Eigen::Vector2d& p, Eigen::Vector2d* tangent) const {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d out(0.0, 0.0);
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      const Eigen::Vector2d d = points[i + 1] - points[i];
      const double len = d.norm();
      if (len <= 0.0) continue;
      const Eigen::Vector2d u = d / len;
      double t = (p - points[i]).dot(u);
      if (i > 0) t = std::max(t, 0.0);
      if (i + 2 < points.size()) t = std::min(t, len);
      const Eigen::Vector2d q = points[i] + t * u;
      const double dist = (p - q).norm();
      if (dist < best) {
        best = dist;
        const Eigen::Vector2d r = p - points[i];
        out = {s_m[i] + t, u.x() * r.y() - u.y() * r.x()};
        if (tangent) *tangent = u;
      }
    }
    return out;
  }
};

std::optional<Rigid2d> PoseAt(const WarningTruthActor& a, int64_t t_ns, const WarningMetricsOptions& o) {
  return InterpolatePose(a.poses, t_ns, o.max_pose_gap_s);
}

// Velocity over ground (world frame) by a central difference, one-sided at the ends of the poses.
std::optional<Eigen::Vector2d> VelocityAt(const WarningTruthActor& a, int64_t t_ns, const WarningMetricsOptions& o) {
  const int64_t h = static_cast<int64_t>(kVelocityHalfStepS * 1e9);
  const auto now = PoseAt(a, t_ns, o);
  auto before = PoseAt(a, t_ns - h, o), after = PoseAt(a, t_ns + h, o);
  int64_t t0 = t_ns - h, t1 = t_ns + h;
  if (!before) {
    before = now;
    t0 = t_ns;
  }
  if (!after) {
    after = now;
    t1 = t_ns;
  }
  if (!before || !after || t1 <= t0) return std::nullopt;
  const int64_t span = t1 - t0;
  return Eigen::Vector2d((after->translation() - before->translation()) / Seconds(span));
}

LanePath FuturePath(const WarningTruthActor& ego, const Rigid2d& T_world_ego, int64_t t_ns, double lookahead_m) {
  LanePath path;
  path.Add(T_world_ego.translation());
  double yaw = T_world_ego.yaw_rad();
  auto it = std::upper_bound(ego.poses.begin(), ego.poses.end(), t_ns,
                             [](int64_t t, const StampedPose2d& p) { return t < p.stamp_ns; });
  for (; it != ego.poses.end() && path.length_m() < lookahead_m; ++it) {
    const Eigen::Vector2d& p = it->T_world_vehicle.translation();
    yaw = it->T_world_vehicle.yaw_rad();
    if ((p - path.points.back()).norm() >= kPathStepM) path.Add(p);
  }
  if (path.length_m() < lookahead_m || path.points.size() < 2) {
    const double rest_m = std::max(lookahead_m - path.length_m(), kPathStepM);
    path.Add(path.points.back() + rest_m * Eigen::Vector2d(std::cos(yaw), std::sin(yaw)));
  }
  return path;
}

struct Run {
  std::size_t first = 0, last = 0;
};

// Maximal runs of indices where `on` holds, runs whose stamps are less than `join_s` apart joined.
std::vector<Run> Runs(const std::vector<int64_t>& stamps, const std::vector<bool>& on, double join_s) {
  std::vector<Run> runs;
  for (std::size_t i = 0; i < on.size(); ++i) {
    if (!on[i]) continue;
    if (!runs.empty() && (runs.back().last + 1 == i || Seconds(stamps[i] - stamps[runs.back().last]) < join_s)) {
      runs.back().last = i;
    } else {
      runs.push_back({i, i});
    }
  }
  return runs;
}

std::vector<WarningEpisode> Episodes(const std::vector<WarningRecord>& records, const std::vector<int64_t>& stamps,
                                     bool cooperative, const std::vector<TrueTtc>& truth, double caution_s,
                                     const WarningMetricsOptions& o) {
  std::vector<bool> warns(records.size(), false);
  for (std::size_t i = 0; i < records.size(); ++i) {
    for (const WarningEntry& e : cooperative ? records[i].cooperative : records[i].own_sensors) {
      if (e.level == WarningEntryLevel::kWarning) warns[i] = true;
    }
  }
  std::vector<WarningEpisode> out;
  for (const Run& r : Runs(stamps, warns, o.episode_merge_s)) {
    WarningEpisode e{stamps[r.first], stamps[r.last], true};
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const double from_start_s = Seconds(stamps[i] - e.start_ns), to_end_s = Seconds(e.end_ns - stamps[i]);
      if (from_start_s >= -o.window_s && to_end_s >= -o.window_s && truth[i].ttc_s && *truth[i].ttc_s < caution_s) {
        e.false_warning = false;
      }
    }
    out.push_back(e);
  }
  return out;
}

std::optional<double> LeadTime(const CollisionEvent& event, const std::vector<WarningEpisode>& episodes, double window_s) {
  std::optional<int64_t> first;
  for (const WarningEpisode& e : episodes) {
    if (e.start_ns <= event.end_ns && Seconds(event.crossing_ns - e.end_ns) <= window_s) {
      first = first ? std::min(*first, e.start_ns) : e.start_ns;
    }
  }
  if (!first) return std::nullopt;
  return Seconds(event.crossing_ns - *first);
}

// The entry of `entries` that is the truth's object ahead, with a TTC; null if none.
const WarningEntry* Matching(const std::vector<WarningEntry>& entries, const TrueTtc& truth, double gate_m) {
  const WarningEntry* best = nullptr;
  double best_m = std::numeric_limits<double>::infinity();
  for (const WarningEntry& e : entries) {
    if (!e.ttc_s) continue;
    const double d_m = std::hypot(e.x_m - truth.object_x_m, e.y_m - truth.object_y_m);
    const bool same_vehicle = truth.object_is_vehicle && e.is_vehicle && e.source_vehicle_id == *truth.object;
    if ((same_vehicle || d_m <= gate_m) && d_m < best_m) {
      best = &e;
      best_m = d_m;
    }
  }
  return best;
}

std::optional<double> Mean(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

}  // namespace

bool WarningMetricsOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .Positive("corridor_half_width_m", corridor_half_width_m)
      .Positive("lookahead_m", lookahead_m)
      .NonNegative("min_closing_speed_mps", min_closing_speed_mps)
      .NonNegative("window_s", window_s)
      .NonNegative("episode_merge_s", episode_merge_s)
      .Positive("max_ttc_s", max_ttc_s)
      .NonNegative("match_gate_m", match_gate_m)
      .Positive("max_pose_gap_s", max_pose_gap_s)
      .ok();
}

std::vector<TrueTtc> TrueTimeToCollision(const WarningTruthActor& ego, const std::vector<WarningTruthActor>& others,
                                         const std::vector<int64_t>& stamps_ns, const WarningMetricsOptions& o) {
  std::vector<TrueTtc> out;
  const double front_m = ego.center_offset_m + 0.5 * ego.length_m;
  for (const int64_t t : stamps_ns) {
    TrueTtc r;
    r.stamp_ns = t;
    const auto T_world_ego = PoseAt(ego, t, o);
    const auto v_ego = VelocityAt(ego, t, o);
    if (!T_world_ego || !v_ego) {
      out.push_back(r);
      continue;
    }
    r.ego_known = true;
    const double heading = T_world_ego->yaw_rad();
    const double speed_mps = v_ego->dot(Eigen::Vector2d(std::cos(heading), std::sin(heading)));
    const LanePath path = FuturePath(ego, *T_world_ego, t, o.lookahead_m);
    double nearest_m = std::numeric_limits<double>::infinity();
    for (const WarningTruthActor& a : others) {
      const auto T_world_a = PoseAt(a, t, o);
      if (!T_world_a) continue;
      const Eigen::Vector2d center = *T_world_a * Eigen::Vector2d(a.center_offset_m, 0.0);
      if ((center - T_world_ego->translation()).norm() > o.lookahead_m + a.length_m) continue;
      Eigen::Vector2d tangent(1.0, 0.0);
      const Eigen::Vector2d c = path.Project(center, &tangent);
      if (c.x() <= front_m) continue;
      double min_s = std::numeric_limits<double>::infinity(), min_l = min_s, max_l = -min_s;
      for (const double u : {-0.5, 0.5}) {
        for (const double w : {-0.5, 0.5}) {
          const Eigen::Vector2d corner =
              path.Project(*T_world_a * Eigen::Vector2d(a.center_offset_m + u * a.length_m, w * a.width_m), nullptr);
          min_s = std::min(min_s, corner.x());
          min_l = std::min(min_l, corner.y());
          max_l = std::max(max_l, corner.y());
        }
      }
      if (max_l < -o.corridor_half_width_m || min_l > o.corridor_half_width_m) continue;
      const double gap_m = std::max(0.0, min_s - front_m);
      if (gap_m >= nearest_m) continue;
      nearest_m = gap_m;
      const auto v_a = VelocityAt(a, t, o);
      r.object = a.id;
      r.object_is_vehicle = a.is_vehicle;
      r.gap_m = gap_m;
      r.closing_speed_mps = speed_mps - (v_a ? v_a->dot(tangent) : 0.0);
      const Eigen::Vector2d in_ego = T_world_ego->inverse() * center;
      r.object_x_m = in_ego.x();
      r.object_y_m = in_ego.y();
      r.ttc_s.reset();
      if (r.closing_speed_mps >= o.min_closing_speed_mps && r.closing_speed_mps > 0.0) {
        r.ttc_s = gap_m / r.closing_speed_mps;  // seed 001 eq. 13
      }
    }
    out.push_back(r);
  }
  return out;
}

StatusOr<WarningMetrics> EvaluateWarnings(const WarningsLog& file, const std::vector<WarningTruthActor>& actors,
                                          const std::vector<std::string>& egos, const WarningMetricsOptions& o) {
  std::string error;
  if (!o.IsValid(&error)) return InvalidArgument("warning metrics: " + error);
  WarningMetrics m;
  std::set<std::string> seen;
  std::vector<double> leads, no_coop_leads, gains;
  for (const std::string& id : egos) {
    if (!seen.insert(id).second) return InvalidArgument("ego " + id + " is given twice");
    const auto records_it = file.vehicles.find(id);
    if (records_it == file.vehicles.end()) return InvalidArgument("ego " + id + ": the warnings file has no records of it");
    const WarningTruthActor* ego = nullptr;
    std::vector<WarningTruthActor> others;
    for (const WarningTruthActor& a : actors) {
      if (a.id == id) ego = &a;
      else others.push_back(a);
    }
    if (!ego) return InvalidArgument("ego " + id + ": the truth has no such vehicle");
    const std::vector<WarningRecord>& records = records_it->second;
    std::vector<int64_t> stamps;
    for (const WarningRecord& r : records) stamps.push_back(r.stamp_ns);
    const std::vector<TrueTtc> truth = TrueTimeToCollision(*ego, others, stamps, o);

    EgoWarningMetrics e;
    e.ego_id = id;
    e.records = records.size();
    e.hours = static_cast<double>(records.size()) * file.interval_s / 3600.0;
    e.cooperative = Episodes(records, stamps, true, truth, file.ttc_caution_s, o);
    e.own_sensors = Episodes(records, stamps, false, truth, file.ttc_caution_s, o);
    std::vector<bool> below(truth.size(), false);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      below[i] = truth[i].ttc_s && *truth[i].ttc_s < file.ttc_warning_s;
      if (truth[i].ttc_s) e.min_true_ttc_s = std::min(e.min_true_ttc_s.value_or(*truth[i].ttc_s), *truth[i].ttc_s);
    }
    for (const Run& run : Runs(stamps, below, o.window_s)) {
      CollisionEvent ev;
      ev.crossing_ns = stamps[run.first];
      if (run.first > 0 && truth[run.first - 1].ttc_s) {  // at or above the threshold: interpolate the crossing
        const double before = *truth[run.first - 1].ttc_s, after = *truth[run.first].ttc_s;
        const double f = (before - file.ttc_warning_s) / (before - after);
        ev.crossing_ns = stamps[run.first - 1] +
                         static_cast<int64_t>(f * static_cast<double>(stamps[run.first] - stamps[run.first - 1]));
      }
      ev.end_ns = stamps[run.last];
      ev.object = truth[run.first].object.value_or("");
      ev.min_true_ttc_s = std::numeric_limits<double>::infinity();
      for (std::size_t i = run.first; i <= run.last; ++i) {
        if (truth[i].ttc_s) ev.min_true_ttc_s = std::min(ev.min_true_ttc_s, *truth[i].ttc_s);
      }
      ev.lead_time_s = LeadTime(ev, e.cooperative, o.window_s);
      ev.no_cooperation_lead_time_s = LeadTime(ev, e.own_sensors, o.window_s);
      if (ev.lead_time_s) leads.push_back(*ev.lead_time_s);
      else ++m.missed_events;
      if (ev.no_cooperation_lead_time_s) no_coop_leads.push_back(*ev.no_cooperation_lead_time_s);
      else ++m.no_cooperation_missed_events;
      if (ev.lead_time_s && ev.no_cooperation_lead_time_s) gains.push_back(*ev.lead_time_s - *ev.no_cooperation_lead_time_s);
      e.events.push_back(ev);
    }
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (!truth[i].ttc_s || *truth[i].ttc_s > o.max_ttc_s) continue;
      if (const WarningEntry* w = Matching(records[i].cooperative, truth[i], o.match_gate_m)) {
        e.ttc_sum_sq_s2 += std::pow(*w->ttc_s - *truth[i].ttc_s, 2);
        ++e.ttc_pairs;
      }
      if (const WarningEntry* w = Matching(records[i].own_sensors, truth[i], o.match_gate_m)) {
        e.no_cooperation_ttc_sum_sq_s2 += std::pow(*w->ttc_s - *truth[i].ttc_s, 2);
        ++e.no_cooperation_ttc_pairs;
      }
    }
    m.events += e.events.size();
    m.warnings += e.cooperative.size();
    m.no_cooperation_warnings += e.own_sensors.size();
    for (const WarningEpisode& w : e.cooperative) m.false_warnings += w.false_warning ? 1 : 0;
    for (const WarningEpisode& w : e.own_sensors) m.no_cooperation_false_warnings += w.false_warning ? 1 : 0;
    m.hours += e.hours;
    m.ttc_pairs += e.ttc_pairs;
    m.no_cooperation_ttc_pairs += e.no_cooperation_ttc_pairs;
    m.egos.push_back(std::move(e));
  }
  double sum_sq = 0.0, no_coop_sum_sq = 0.0;
  for (const EgoWarningMetrics& e : m.egos) {
    sum_sq += e.ttc_sum_sq_s2;
    no_coop_sum_sq += e.no_cooperation_ttc_sum_sq_s2;
  }
  if (m.ttc_pairs > 0) m.ttc_rmse_s = std::sqrt(sum_sq / static_cast<double>(m.ttc_pairs));
  if (m.no_cooperation_ttc_pairs > 0) {
    m.no_cooperation_ttc_rmse_s = std::sqrt(no_coop_sum_sq / static_cast<double>(m.no_cooperation_ttc_pairs));
  }
  m.warning_lead_time_s = Mean(leads);
  m.no_cooperation_lead_time_s = Mean(no_coop_leads);
  m.lead_time_gain_s = Mean(gains);
  if (m.hours > 0.0) {
    m.false_warnings_per_hour = static_cast<double>(m.false_warnings) / m.hours;
    m.no_cooperation_false_warnings_per_hour = static_cast<double>(m.no_cooperation_false_warnings) / m.hours;
  }
  return m;
}

}  // namespace fleetslam
