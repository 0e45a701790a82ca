#include "tools/sim/speed_profile.h"

#include <algorithm>
#include <cmath>

namespace fleetslam::sim {

SpeedProfile SpeedProfile::Constant(double speed_mps) {
  SpeedProfile p;
  p.constant_mps_ = speed_mps;
  return p;
}

SpeedProfile SpeedProfile::FromSamples(std::vector<Sample> samples) {
  SpeedProfile p;
  p.samples_ = std::move(samples);
  if (p.samples_.size() == 1) p.constant_mps_ = p.samples_[0].v_mps;
  if (p.samples_.size() < 2) p.samples_.clear();
  return p;
}

SpeedProfile SpeedProfile::FromSpeedFunction(const std::function<double(double)>& speed_mps, double duration_s,
                                             double dt_s) {
  std::vector<Sample> samples;
  double s = 0.0, v = std::max(0.0, speed_mps(0.0));
  samples.push_back({0.0, 0.0, v});
  const int n = static_cast<int>(std::ceil(duration_s / dt_s));
  for (int i = 1; i <= n; ++i) {
    const double t = i * dt_s;
    const double v_next = std::max(0.0, speed_mps(t));
    s += 0.5 * (v + v_next) * dt_s;
    v = v_next;
    samples.push_back({t, s, v});
  }
  return FromSamples(std::move(samples));
}

std::size_t SpeedProfile::Segment(double t_s) const {
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t_s, [](double t, const Sample& x) { return t < x.t_s; });
  const std::size_t i = it == samples_.begin() ? 0 : static_cast<std::size_t>(it - samples_.begin()) - 1;
  return std::min(i, samples_.size() - 2);
}

double SpeedProfile::DistanceAt(double t_s) const {
  if (samples_.empty()) return constant_mps_ * t_s;
  if (t_s <= samples_.front().t_s) return samples_.front().s_m + samples_.front().v_mps * (t_s - samples_.front().t_s);
  if (t_s >= samples_.back().t_s) return samples_.back().s_m + samples_.back().v_mps * (t_s - samples_.back().t_s);
  const Sample& a = samples_[Segment(t_s)];
  const double dt = t_s - a.t_s;
  return a.s_m + a.v_mps * dt + 0.5 * AccelerationAt(t_s) * dt * dt;
}

double SpeedProfile::SpeedAt(double t_s) const {
  if (samples_.empty()) return constant_mps_;
  if (t_s <= samples_.front().t_s) return samples_.front().v_mps;
  if (t_s >= samples_.back().t_s) return samples_.back().v_mps;
  const Sample& a = samples_[Segment(t_s)];
  return a.v_mps + AccelerationAt(t_s) * (t_s - a.t_s);
}

double SpeedProfile::AccelerationAt(double t_s) const {
  if (samples_.empty() || t_s < samples_.front().t_s || t_s >= samples_.back().t_s) return 0.0;
  const std::size_t i = Segment(t_s);
  const Sample &a = samples_[i], &b = samples_[i + 1];
  return (b.v_mps - a.v_mps) / (b.t_s - a.t_s);
}

SpeedProfile SpeedProfile::Delayed(double delay_s) const {
  if (samples_.empty()) return *this;
  const double s0 = DistanceAt(-delay_s);
  std::vector<Sample> out;
  out.reserve(samples_.size());
  for (const Sample& x : samples_) out.push_back({x.t_s + delay_s, x.s_m - s0, x.v_mps});
  return FromSamples(std::move(out));
}

SpeedProfile PlanSpeed(const Path& path, double start_s_m, const SpeedPlanOptions& o, double duration_s) {
  constexpr double kStepM = 0.5;
  double horizon_m = 1.05 * o.cruise_mps * duration_s + 100.0;
  if (path.open()) horizon_m = std::min(horizon_m, std::max(0.0, path.length_m() - start_s_m));
  const std::size_t n = static_cast<std::size_t>(std::ceil(horizon_m / kStepM)) + 1;
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double k = std::abs(path.At(start_s_m + kStepM * static_cast<double>(i)).curvature_1pm);
    v[i] = k > 1e-9 ? std::min(o.cruise_mps, std::sqrt(o.max_lateral_accel_mps2 / k)) : o.cruise_mps;
  }
  if (path.open() && start_s_m + horizon_m >= path.length_m() - 1e-6) v.back() = 0.0;
  // Brake early enough for what comes (backward pass), accelerate no harder than allowed (forward pass).
  for (std::size_t i = n - 1; i-- > 0;) v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * o.max_decel_mps2 * kStepM));
  if (o.initial_speed_mps >= 0.0) v[0] = std::min(v[0], o.initial_speed_mps);
  for (std::size_t i = 0; i + 1 < n; ++i) v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2.0 * o.max_accel_mps2 * kStepM));

  std::vector<SpeedProfile::Sample> samples;
  samples.push_back({0.0, 0.0, v[0]});
  double t = 0.0;
  for (std::size_t i = 0; i + 1 < n && t <= duration_s; ++i) {
    const double mean = 0.5 * (v[i] + v[i + 1]);
    if (mean < 1e-6) break;  // stopped for good at the end of an open path
    t += kStepM / mean;
    samples.push_back({t, kStepM * static_cast<double>(i + 1), v[i + 1]});
  }
  return SpeedProfile::FromSamples(std::move(samples));
}

}  // namespace fleetslam::sim
