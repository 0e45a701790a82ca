#include "core/eval/warning_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/common/math.h"
#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

constexpr int64_t kT0Ns = 1'000'000'000'000;  // the data clock's origin
constexpr int64_t kCentisecondNs = 10'000'000;

int64_t Stamp(double t_s) { return kT0Ns + static_cast<int64_t>(std::llround(t_s * 1e9)); }

// An actor with the default car body whose pose at t is pose(t), at 100 Hz over [0, duration_s].
WarningTruthActor Car(const std::string& id, const std::function<Rigid2d(double)>& pose, double duration_s = 20.0) {
  WarningTruthActor a;
  a.id = id;
  a.is_vehicle = true;
  a.length_m = 4.6;
  a.width_m = 1.8;
  a.center_offset_m = 1.4;  // the front bumper 3.7 m ahead of the rear axle
  for (int64_t k = 0; k * kCentisecondNs <= static_cast<int64_t>(duration_s * 1e9); ++k) {
    a.poses.push_back({kT0Ns + k * kCentisecondNs, pose(static_cast<double>(k) * 0.01)});
  }
  return a;
}

// The ego drives along x at 10 m/s; 40 m ahead (rear axle to rear axle: 35.4 m bumper to bumper) a car at the
// same speed brakes at t = 5 s at 5 m/s^2 to a stop (at t = 7 s, 60 m further on); an oncoming car passes in the
// next lane. After the braking (tau = t - 5): gap 35.4 - 2.5 tau^2 closing at 5 tau until tau = 2, then
// 25.4 - 10 (tau - 2) closing at 10 m/s: the true TTC crosses 2 s at tau = 2.54 (gap 20 m), t = 7.54 s, and
// 3 s at 2.5 tau^2 + 15 tau - 35.4 = 0, tau = 1.81, t = 6.81 s.
double LeadDistance(double t) {
  if (t < 5.0) return 10.0 * t;
  const double tau = std::min(t - 5.0, 2.0);
  return 50.0 + 10.0 * tau - 2.5 * tau * tau;
}
std::vector<WarningTruthActor> BrakingAhead() {
  return {Car("ego", [](double t) { return Rigid2d({10.0 * t, 0.0}, 0.0); }),
          Car("lead", [](double t) { return Rigid2d({40.0 + LeadDistance(t), 0.0}, 0.0); }),
          Car("oncoming", [](double t) { return Rigid2d({300.0 - 15.0 * t, 3.5}, kPi); })};
}

std::vector<int64_t> Stamps(double from_s, double to_s) {
  std::vector<int64_t> out;
  for (int i = static_cast<int>(std::lround(from_s * 10)); i <= static_cast<int>(std::lround(to_s * 10)); ++i) {
    out.push_back(Stamp(0.1 * i));
  }
  return out;
}

TEST(WarningMetricsTest, OptionsNameTheirKeys) {
  testing::ExpectErrorsNameTheirKeys<WarningMetricsOptions>({
      FLEETSLAM_SPOIL(corridor_half_width_m, 0.0),
      FLEETSLAM_SPOIL(lookahead_m, -1.0),
      FLEETSLAM_SPOIL(min_closing_speed_mps, -0.1),
      FLEETSLAM_SPOIL(window_s, -1.0),
      FLEETSLAM_SPOIL(episode_merge_s, -1.0),
      FLEETSLAM_SPOIL(max_ttc_s, 0.0),
      FLEETSLAM_SPOIL(match_gate_m, -1.0),
      FLEETSLAM_SPOIL(max_pose_gap_s, 0.0),
  });
}

// Eq. 13 on the truth, by hand: before the braking nothing closes (the car ahead has no TTC); at t = 6 s the gap
// is 35.4 - 2.5 = 32.9 m closing at 5 m/s (6.58 s), at 7.2 s 23.4 m at 10 m/s (2.34 s). The oncoming car is
// never in the lane.
TEST(WarningMetricsTest, TrueTimeToCollisionOfTheCarAhead) {
  const auto actors = BrakingAhead();
  const auto ttc = TrueTimeToCollision(actors[0], {actors[1], actors[2]}, {Stamp(2.0), Stamp(6.0), Stamp(7.2), Stamp(30.0)},
                                       WarningMetricsOptions{});
  ASSERT_EQ(ttc.size(), 4u);
  EXPECT_EQ(ttc[0].object.value_or(""), "lead");
  EXPECT_NEAR(ttc[0].gap_m, 35.4, 1e-6);
  EXPECT_FALSE(ttc[0].ttc_s.has_value());
  EXPECT_NEAR(ttc[0].object_x_m, 41.4, 1e-6);  // its centre in the ego frame
  ASSERT_TRUE(ttc[1].ttc_s.has_value());
  EXPECT_NEAR(ttc[1].gap_m, 32.9, 1e-6);
  EXPECT_NEAR(ttc[1].closing_speed_mps, 5.0, 1e-6);
  EXPECT_NEAR(*ttc[1].ttc_s, 32.9 / 5.0, 1e-6);
  EXPECT_NEAR(*ttc[2].ttc_s, 2.34, 1e-6);
  EXPECT_TRUE(ttc[2].object_is_vehicle);
  EXPECT_FALSE(ttc[3].ego_known);  // beyond the truth
  EXPECT_FALSE(ttc[3].object.has_value());
}

// The lane is where the ego truly drives: round a left bend of 50 m radius a stopped car on the ego's path, its
// centre 30 m round the arc from the ego's rear axle, is 30 - 3.7 - 2.3 = 24 m ahead (TTC 2.4 s at 10 m/s); a car
// on the tangent straight ahead (the road's edge) is off the path and not the object ahead.
TEST(WarningMetricsTest, TheLaneFollowsTheEgosPathRoundABend) {
  constexpr double kR = 50.0;
  const auto on_circle = [](double arc_m) {
    const double th = arc_m / kR;
    return Rigid2d({kR * std::sin(th), kR * (1.0 - std::cos(th))}, th);
  };
  const WarningTruthActor ego = Car("ego", [&](double t) { return on_circle(10.0 * t); });
  const WarningTruthActor stopped = Car("stopped", [&](double) { return on_circle(30.0 - 1.4); });
  const WarningTruthActor tangent = Car("tangent", [](double) { return Rigid2d({3.7 + 15.0 + 0.9, 0.0}, 0.0); });
  const auto ttc = TrueTimeToCollision(ego, {tangent, stopped}, {Stamp(0.0)}, WarningMetricsOptions{});
  ASSERT_EQ(ttc.size(), 1u);
  EXPECT_EQ(ttc[0].object.value_or(""), "stopped");
  EXPECT_NEAR(ttc[0].gap_m, 24.0, 0.1);  // its inner rear corner, 0.9 m inside the arc: a little less
  ASSERT_TRUE(ttc[0].ttc_s.has_value());
  EXPECT_NEAR(*ttc[0].ttc_s, 2.4, 0.02);
  // On a straight road the tangent car is 15 m ahead and the object.
  const WarningTruthActor straight = Car("ego", [](double t) { return Rigid2d({10.0 * t, 0.0}, 0.0); });
  EXPECT_EQ(TrueTimeToCollision(straight, {tangent, stopped}, {Stamp(0.0)}, WarningMetricsOptions{})[0].object.value_or(""),
            "tangent");
}

WarningEntry Entry(WarningEntryLevel level, const std::string& source, bool is_vehicle, std::optional<double> ttc_s,
                   double x_m) {
  WarningEntry e;
  e.level = level;
  e.source_vehicle_id = source;
  e.is_vehicle = is_vehicle;
  e.ttc_s = ttc_s;
  e.x_m = x_m;
  return e;
}

// The ego's records every 0.1 s over [0, 12] s: a cooperative WARNING over [1.0, 1.3] s (nothing is closing then:
// false) and from 7.0 s (0.54 s before the true TTC crosses 2 s at 7.54 s); its own sensors warn from 7.8 s (late,
// -0.26 s); `own_warns` false: they never do (missed).
WarningsLog FileWith(bool own_warns) {
  WarningsLog f;
  f.interval_s = 0.1;
  f.ttc_warning_s = 2.0;
  f.ttc_caution_s = 3.0;
  for (const int64_t stamp : Stamps(0.0, 12.0)) {
    const double t = 1e-9 * static_cast<double>(stamp - kT0Ns);
    WarningRecord r;
    r.stamp_ns = stamp;
    const bool coop = (t > 0.95 && t < 1.35) || (t > 6.95 && t < 9.75);
    const bool own = own_warns && t > 7.75 && t < 9.75;
    r.cooperative.push_back(Entry(coop ? WarningEntryLevel::kWarning : WarningEntryLevel::kNone, "lead", true, std::nullopt, 40.0));
    r.own_sensors.push_back(Entry(own ? WarningEntryLevel::kWarning : WarningEntryLevel::kCaution, "ego", false, std::nullopt, 40.0));
    f.vehicles["ego"].push_back(r);
  }
  return f;
}

TEST(WarningMetricsTest, LeadTimesLateAndFalseWarnings) {
  const auto m = EvaluateWarnings(FileWith(true), BrakingAhead(), {"ego"}, WarningMetricsOptions{});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  ASSERT_EQ(m->egos.size(), 1u);
  ASSERT_EQ(m->egos[0].events.size(), 1u);
  const CollisionEvent& ev = m->egos[0].events[0];
  EXPECT_NEAR(1e-9 * static_cast<double>(ev.crossing_ns - kT0Ns), 7.54, 1e-3);
  EXPECT_EQ(ev.object, "lead");
  EXPECT_NEAR(ev.min_true_ttc_s, 0.0, 1e-9);  // the ego does not brake: it hits the car
  EXPECT_NEAR(*m->warning_lead_time_s, 0.54, 1e-3);
  EXPECT_NEAR(*m->no_cooperation_lead_time_s, -0.26, 1e-3);
  EXPECT_NEAR(*m->lead_time_gain_s, 0.80, 1e-3);
  EXPECT_EQ(m->warnings, 2u);
  EXPECT_EQ(m->false_warnings, 1u);
  ASSERT_EQ(m->egos[0].cooperative.size(), 2u);
  EXPECT_TRUE(m->egos[0].cooperative[0].false_warning);
  EXPECT_FALSE(m->egos[0].cooperative[1].false_warning);
  EXPECT_EQ(m->no_cooperation_warnings, 1u);
  EXPECT_EQ(m->no_cooperation_false_warnings, 0u);
  EXPECT_NEAR(m->hours, 121 * 0.1 / 3600.0, 1e-12);
  EXPECT_NEAR(m->false_warnings_per_hour, 1.0 / m->hours, 1e-9);
  EXPECT_EQ(m->missed_events, 0u);
  EXPECT_FALSE(m->ttc_rmse_s.has_value());  // no entry had a TTC

  // Without any own-sensor warning the event is missed without cooperation: no lead, no gain.
  const auto none = EvaluateWarnings(FileWith(false), BrakingAhead(), {"ego"}, WarningMetricsOptions{});
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->no_cooperation_lead_time_s.has_value());
  EXPECT_FALSE(none->lead_time_gain_s.has_value());
  EXPECT_EQ(none->no_cooperation_missed_events, 1u);
  EXPECT_EQ(none->no_cooperation_warnings, 0u);
  EXPECT_NEAR(*none->warning_lead_time_s, 0.54, 1e-3);
}

// A warning 3 s or less before the true TTC falls under the caution threshold (6.81 s) is not false; 3.2 s
// before, it is.
TEST(WarningMetricsTest, TheFalseWarningWindow) {
  for (const auto& [at_s, is_false] : {std::pair{3.9, false}, std::pair{3.6, true}}) {
    WarningsLog f = FileWith(true);
    for (WarningRecord& r : f.vehicles["ego"]) {
      const double t = 1e-9 * static_cast<double>(r.stamp_ns - kT0Ns);
      r.cooperative[0].level = std::abs(t - at_s) < 0.05 ? WarningEntryLevel::kWarning : WarningEntryLevel::kNone;
    }
    const auto m = EvaluateWarnings(f, BrakingAhead(), {"ego"}, WarningMetricsOptions{});
    ASSERT_TRUE(m.ok());
    ASSERT_EQ(m->egos[0].cooperative.size(), 1u);
    EXPECT_EQ(m->egos[0].cooperative[0].false_warning, is_false) << at_s;
  }
}

// TTC errors: the fleet vehicle matched by its id (0.5 s too high), a track of it by its position (0.3 s too low,
// 0.5 m off); a track far from the truth's object is not it.
TEST(WarningMetricsTest, TtcRmseMatchesTheTruthsObject) {
  const auto actors = BrakingAhead();
  WarningsLog f = FileWith(true);
  std::vector<int64_t> stamps;
  for (const WarningRecord& r : f.vehicles["ego"]) stamps.push_back(r.stamp_ns);
  const auto truth = TrueTimeToCollision(actors[0], {actors[1], actors[2]}, stamps, WarningMetricsOptions{});
  std::size_t expected = 0;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    WarningRecord& r = f.vehicles["ego"][i];
    r.cooperative.push_back(Entry(WarningEntryLevel::kNone, "elsewhere", false, 0.1, 90.0));
    if (!truth[i].ttc_s || *truth[i].ttc_s > 10.0) continue;
    ++expected;
    r.cooperative[0].ttc_s = *truth[i].ttc_s + 0.5;
    r.cooperative[0].x_m = truth[i].object_x_m + 5.0;  // matched by id however far its centre is
    r.own_sensors[0].ttc_s = *truth[i].ttc_s - 0.3;
    r.own_sensors[0].x_m = truth[i].object_x_m + 0.5;
  }
  ASSERT_GT(expected, 10u);
  const auto m = EvaluateWarnings(f, actors, {"ego"}, WarningMetricsOptions{});
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->ttc_pairs, expected);
  EXPECT_NEAR(*m->ttc_rmse_s, 0.5, 1e-9);
  EXPECT_EQ(m->no_cooperation_ttc_pairs, expected);
  EXPECT_NEAR(*m->no_cooperation_ttc_rmse_s, 0.3, 1e-9);
}

TEST(WarningMetricsTest, UnknownEgosAreErrors) {
  EXPECT_FALSE(EvaluateWarnings(FileWith(true), BrakingAhead(), {"lead"}, WarningMetricsOptions{}).ok());
  EXPECT_FALSE(EvaluateWarnings(FileWith(true), BrakingAhead(), {"ego", "ego"}, WarningMetricsOptions{}).ok());
  WarningsLog f = FileWith(true);
  f.vehicles["ghost"] = f.vehicles["ego"];
  const auto m = EvaluateWarnings(f, BrakingAhead(), {"ghost"}, WarningMetricsOptions{});
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("ghost"), std::string::npos);
}

}  // namespace
}  // namespace fleetslam
