// `fleetslam eval warnings`: how early and how falsely a run warned of forward collisions (warnings.json of
// `fleetslam run --out DIR`, core/eval/warnings_file.h) against the simulator's truth (core/eval/warning_metrics.h:
// the definitions of every figure).
#include <cstdio>
#include <fstream>
#include <sstream>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/warnings_file.h"
#include "core/eval/warning_metrics.h"
#include "core/eval/warnings_file.h"
#include "tools/sim/truth.h"

namespace fleetslam::cli {
namespace {

nlohmann::json OrNull(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
double Seconds(int64_t ns) { return 1e-9 * static_cast<double>(ns); }

// Every vehicle and mover of the truth, with its body.
std::vector<WarningTruthActor> Actors(const sim::Truth& truth) {
  std::vector<WarningTruthActor> out;
  for (const auto& [id, poses] : truth.poses) {
    WarningTruthActor a;
    a.id = id;
    a.is_vehicle = true;
    a.poses = poses;
    const auto body = truth.bodies.find(id);
    const sim::Truth::Body b = body != truth.bodies.end() ? body->second : sim::Truth::Body{4.6, 1.8, 1.4};
    a.length_m = b.length_m;
    a.width_m = b.width_m;
    a.center_offset_m = b.center_offset_m;
    out.push_back(std::move(a));
  }
  for (std::size_t k = 0; k < truth.movers.size(); ++k) {
    const sim::MoverTrack& m = truth.movers[k];
    WarningTruthActor a;
    a.id = "mover " + std::to_string(k) + " (" + m.kind + ")";
    a.poses = m.poses;
    a.length_m = m.length_m;
    a.width_m = m.width_m;
    a.center_offset_m = m.center_offset_m;
    out.push_back(std::move(a));
  }
  return out;
}

nlohmann::json EgoJson(const EgoWarningMetrics& e, int64_t t0_ns) {
  nlohmann::json events = nlohmann::json::array(), coop = nlohmann::json::array(), own = nlohmann::json::array();
  for (const CollisionEvent& ev : e.events) {
    events.push_back({{"crossing_s", Seconds(ev.crossing_ns - t0_ns)}, {"end_s", Seconds(ev.end_ns - t0_ns)},
                      {"object", ev.object}, {"min_true_ttc_s", ev.min_true_ttc_s},
                      {"warning_lead_time_s", OrNull(ev.lead_time_s)},
                      {"no_cooperation_lead_time_s", OrNull(ev.no_cooperation_lead_time_s)}});
  }
  for (const auto& [list, out] : {std::pair{&e.cooperative, &coop}, std::pair{&e.own_sensors, &own}}) {
    for (const WarningEpisode& w : *list) {
      out->push_back({{"start_s", Seconds(w.start_ns - t0_ns)}, {"end_s", Seconds(w.end_ns - t0_ns)},
                      {"false_warning", w.false_warning}});
    }
  }
  return {{"ego", e.ego_id}, {"records", e.records}, {"hours", e.hours}, {"min_true_ttc_s", OrNull(e.min_true_ttc_s)},
          {"events", events}, {"cooperative_warnings", coop}, {"own_sensor_warnings", own},
          {"ttc_pairs", e.ttc_pairs}, {"no_cooperation_ttc_pairs", e.no_cooperation_ttc_pairs}};
}

}  // namespace

int EvalWarnings(const Global& g, const EvalWarningsOptions& o) {
  const std::string what = "eval warnings";
  auto truth = sim::ReadTruth(o.reference);
  if (!truth.ok()) return Fail(what + ": --reference", truth.status());
  const std::string path = o.run_dir + "/" + kWarningsFileName;
  std::ifstream in(path);
  if (!in) return Fail(what, NotFound("--run: cannot read " + path + " (written by fleetslam run --out)"));
  std::stringstream text;
  text << in.rdbuf();
  auto file = ParseWarningsFile(text.str(), path);
  if (!file.ok()) return Fail(what, file.status());
  std::vector<std::string> egos;
  if (!o.ego.empty()) {
    egos.push_back(o.ego);
  } else {
    for (const auto& [id, records] : file->vehicles) egos.push_back(id);
  }
  WarningMetricsOptions options;
  options.corridor_half_width_m = o.corridor_half_width_m;
  options.window_s = o.window_s;
  const auto m = EvaluateWarnings(*file, Actors(*truth), egos, options);
  if (!m.ok()) return Fail(what, m.status().WithContext(o.reference + " vs " + path));
  // Times in the output: seconds from the truth's first pose.
  int64_t t0_ns = 0;
  for (const auto& [id, poses] : truth->poses) {
    if (!poses.empty() && (t0_ns == 0 || poses.front().stamp_ns < t0_ns)) t0_ns = poses.front().stamp_ns;
  }
  nlohmann::json per_ego = nlohmann::json::array();
  for (const EgoWarningMetrics& e : m->egos) per_ego.push_back(EgoJson(e, t0_ns));
  const nlohmann::json j = {
      {"warning_lead_time_s", OrNull(m->warning_lead_time_s)},
      {"no_cooperation_lead_time_s", OrNull(m->no_cooperation_lead_time_s)},
      {"lead_time_gain_s", OrNull(m->lead_time_gain_s)},
      {"ttc_rmse_s", OrNull(m->ttc_rmse_s)},
      {"no_cooperation_ttc_rmse_s", OrNull(m->no_cooperation_ttc_rmse_s)},
      {"ttc_pairs", m->ttc_pairs},
      {"no_cooperation_ttc_pairs", m->no_cooperation_ttc_pairs},
      {"warnings", m->warnings},
      {"no_cooperation_warnings", m->no_cooperation_warnings},
      {"false_warnings", m->false_warnings},
      {"no_cooperation_false_warnings", m->no_cooperation_false_warnings},
      {"false_warnings_per_hour", m->false_warnings_per_hour},
      {"no_cooperation_false_warnings_per_hour", m->no_cooperation_false_warnings_per_hour},
      {"events", m->events},
      {"missed_events", m->missed_events},
      {"no_cooperation_missed_events", m->no_cooperation_missed_events},
      {"hours", m->hours},
      {"ttc_warning_s", file->ttc_warning_s},
      {"ttc_caution_s", file->ttc_caution_s},
      {"window_s", options.window_s},
      {"corridor_half_width_m", options.corridor_half_width_m},
      {"egos", per_ego}};
  if (g.json) {
    PrintJson(j);
    return 0;
  }
  const auto fmt = [](const std::optional<double>& v) {
    char b[32];
    if (!v) return std::string("n/a");
    std::snprintf(b, sizeof(b), "%+.2f s", *v);
    return std::string(b);
  };
  std::printf("%zu events (true TTC < %.1f s): lead %s with cooperation, %s without (gain %s); missed %zu / %zu\n",
              m->events, file->ttc_warning_s, fmt(m->warning_lead_time_s).c_str(),
              fmt(m->no_cooperation_lead_time_s).c_str(), fmt(m->lead_time_gain_s).c_str(), m->missed_events,
              m->no_cooperation_missed_events);
  std::printf("warnings %zu (%zu false, %.2f per hour over %.3f h); without cooperation %zu (%zu false)\n", m->warnings,
              m->false_warnings, m->false_warnings_per_hour, m->hours, m->no_cooperation_warnings,
              m->no_cooperation_false_warnings);
  std::printf("TTC RMSE %s over %zu records; without cooperation %s over %zu\n", fmt(m->ttc_rmse_s).c_str(),
              m->ttc_pairs, fmt(m->no_cooperation_ttc_rmse_s).c_str(), m->no_cooperation_ttc_pairs);
  return 0;
}

}  // namespace fleetslam::cli
