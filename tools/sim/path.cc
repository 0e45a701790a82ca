#include "tools/sim/path.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/common/math.h"

namespace fleetslam::sim {
namespace {

constexpr double kFlat = 1e-12;

Rigid2d Advance(const Rigid2d& start, double s, double k) {
  const double th = start.yaw_rad();
  if (std::abs(k) < kFlat) return Rigid2d(start.translation() + s * Eigen::Vector2d(std::cos(th), std::sin(th)), th);
  const double dth = k * s;
  const Eigen::Vector2d d((std::sin(th + dth) - std::sin(th)) / k, (std::cos(th) - std::cos(th + dth)) / k);
  return Rigid2d(start.translation() + d, th + dth);
}

// From `start` (where the curvature is k), `length` on with curvature k + rate * t: the Fresnel-type
// integral of (cos θ, sin θ), θ = θ0 + k t + rate t² / 2, by 5-point Gauss-Legendre (exact for polynomials
// of degree 9; the nodes keep the heading change per step small).
Rigid2d AdvanceClothoid(const Rigid2d& start, double length, double k, double rate) {
  static constexpr double kX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                   0.9061798459386640};
  static constexpr double kW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                   0.2369268850561891};
  const double th0 = start.yaw_rad();
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  for (int i = 0; i < 5; ++i) {
    const double t = 0.5 * length * (kX[i] + 1.0);
    const double th = th0 + k * t + 0.5 * rate * t * t;
    d += 0.5 * length * kW[i] * Eigen::Vector2d(std::cos(th), std::sin(th));
  }
  return Rigid2d(start.translation() + d, th0 + k * length + 0.5 * rate * length * length);
}

struct Seg {
  double length_m, k0_1pm, k1_1pm;
};

bool IsStraight(const Seg& s) { return std::abs(s.k0_1pm) < kFlat && std::abs(s.k1_1pm) < kFlat; }

Rigid2d EndOf(const Rigid2d& start, const std::vector<Seg>& segs) {
  Path p(start);
  for (const Seg& s : segs) p.Clothoid(s.length_m, s.k0_1pm, s.k1_1pm);
  return p.End();
}

}  // namespace

Path::Piece Path::MakePiece(const Rigid2d& base_start, double base_length_m, double k0_1pm, double k1_1pm,
                            double offset_m) {
  Piece p;
  p.base_start = base_start;
  p.base_length_m = base_length_m;
  p.k0_1pm = k0_1pm;
  p.k1_1pm = k1_1pm;
  p.offset_m = offset_m;
  assert(1.0 - offset_m * k0_1pm > 0.0 && 1.0 - offset_m * k1_1pm > 0.0 &&
         "Path::Offset: the offset is larger than a curve's radius");
  p.length_m = base_length_m * (1.0 - 0.5 * offset_m * (k0_1pm + k1_1pm));
  if (std::abs(k1_1pm - k0_1pm) > kFlat && base_length_m > 0.0) {
    // Nodes at most 2 m and 0.05 rad apart.
    const double turn = std::max(std::abs(k0_1pm), std::abs(k1_1pm)) * base_length_m;
    const int n = static_cast<int>(std::ceil(std::max(base_length_m / 2.0, turn / 0.05)));
    const double h = base_length_m / n, rate = (k1_1pm - k0_1pm) / base_length_m;
    p.nodes.reserve(n + 1);
    p.nodes.push_back(base_start);
    for (int i = 0; i < n; ++i) p.nodes.push_back(AdvanceClothoid(p.nodes.back(), h, k0_1pm + rate * h * i, rate));
  }
  return p;
}

Rigid2d Path::BasePose(const Piece& p, double u_m) {
  if (p.nodes.empty()) return Advance(p.base_start, u_m, p.k0_1pm);
  const int n = static_cast<int>(p.nodes.size()) - 1;
  const double h = p.base_length_m / n, rate = (p.k1_1pm - p.k0_1pm) / p.base_length_m;
  const int i = std::clamp(static_cast<int>(std::floor(u_m / h)), 0, n - 1);
  return AdvanceClothoid(p.nodes[i], u_m - h * i, p.k0_1pm + rate * h * i, rate);
}

PathPoint Path::PieceAt(const Piece& p, double along_m) {
  const double rate = p.base_length_m > 0.0 ? (p.k1_1pm - p.k0_1pm) / p.base_length_m : 0.0;
  // Invert s(u) = b u + a u² (the offset curve's arc length), in the form that is stable as a -> 0.
  const double a = -0.5 * p.offset_m * rate, b = 1.0 - p.offset_m * p.k0_1pm;
  const double u = std::clamp(2.0 * along_m / (b + std::sqrt(std::max(0.0, b * b + 4.0 * a * along_m))), 0.0,
                              p.base_length_m);
  const double k = p.k0_1pm + rate * u;
  return {BasePose(p, u) * Rigid2d({0.0, p.offset_m}, 0.0), k / (1.0 - p.offset_m * k)};
}

void Path::Append(Piece p) {
  p.start_s_m = length_m_;
  length_m_ += p.length_m;
  pieces_.push_back(std::move(p));
}

Rigid2d Path::End() const {
  if (pieces_.empty()) return start_;
  return PieceAt(pieces_.back(), pieces_.back().length_m).T_world_vehicle;
}

Path& Path::Straight(double length_m) {
  Append(MakePiece(End(), length_m, 0.0, 0.0, 0.0));
  return *this;
}

Path& Path::Arc(double radius_m, double angle_rad) {
  const double k = (angle_rad >= 0 ? 1.0 : -1.0) / radius_m;
  Append(MakePiece(End(), radius_m * std::abs(angle_rad), k, k, 0.0));
  return *this;
}

Path& Path::Clothoid(double length_m, double from_1pm, double to_1pm) {
  Append(MakePiece(End(), length_m, from_1pm, to_1pm, 0.0));
  return *this;
}

Path& Path::SetOpen(bool open) {
  open_ = open;
  return *this;
}

PathPoint Path::At(double s_m) const {
  if (pieces_.empty()) return {start_, 0.0};
  double s = s_m;
  if (open_) {
    s = std::clamp(s, 0.0, length_m_);
  } else {
    s = std::fmod(s, length_m_);
    if (s < 0) s += length_m_;
  }
  // The last piece starting at or before s.
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s, [](double v, const Piece& p) { return v < p.start_s_m; });
  const Piece& p = it == pieces_.begin() ? pieces_.front() : *std::prev(it);
  return PieceAt(p, std::clamp(s - p.start_s_m, 0.0, p.length_m));
}

Path Path::Offset(double left_m) const {
  Path out(start_ * Rigid2d({0.0, left_m}, 0.0));
  out.open_ = open_;
  for (const Piece& p : pieces_) out.Append(MakePiece(p.base_start, p.base_length_m, p.k0_1pm, p.k1_1pm, p.offset_m + left_m));
  return out;
}

Path Path::Reversed() const {
  Path out(End() * Rigid2d({0.0, 0.0}, kPi));
  out.open_ = open_;
  for (auto it = pieces_.rbegin(); it != pieces_.rend(); ++it) {
    // Driven backwards, a left turn is a right turn of the same radius, and left is right.
    const Rigid2d base_end = BasePose(*it, it->base_length_m) * Rigid2d({0.0, 0.0}, kPi);
    out.Append(MakePiece(base_end, it->base_length_m, -it->k1_1pm, -it->k0_1pm, -it->offset_m));
  }
  return out;
}

Path Path::WithTransitions(double design_speed_mps, double max_lateral_jerk_mps3) const {
  // The nominal pieces, consecutive ones of equal curvature merged.
  std::vector<Seg> segs;
  for (const Piece& p : pieces_) {
    assert(p.offset_m == 0.0 && p.k0_1pm == p.k1_1pm && "Path::WithTransitions: straights and arcs only");
    if (p.base_length_m <= 1e-9) continue;
    if (!segs.empty() && std::abs(segs.back().k0_1pm - p.k0_1pm) < kFlat) {
      segs.back().length_m += p.base_length_m;
    } else {
      segs.push_back({p.base_length_m, p.k0_1pm, p.k0_1pm});
    }
  }
  if (segs.size() < 2) return *this;
  // A closed path is eased from the middle of its longest straight (where nothing changes), and started
  // again where its original start maps to. `origin_s` is that middle's nominal arc length.
  double origin_s = 0.0;
  if (!open_) {
    if (std::abs(segs.front().k0_1pm - segs.back().k0_1pm) < kFlat) {
      origin_s = -segs.back().length_m;
      segs.front().length_m += segs.back().length_m;
      segs.pop_back();
    }
    int longest = -1;
    for (int i = 0; i < static_cast<int>(segs.size()); ++i) {
      if (IsStraight(segs[i]) && (longest < 0 || segs[i].length_m > segs[longest].length_m)) longest = i;
    }
    if (longest < 0 || segs.size() < 2) return *this;  // no straight to keep the loop closed with
    for (int i = 0; i < longest; ++i) origin_s += segs[i].length_m;
    origin_s += 0.5 * segs[longest].length_m;
    std::vector<Seg> rotated{{0.5 * segs[longest].length_m, 0.0, 0.0}};
    for (std::size_t i = 1; i < segs.size(); ++i) rotated.push_back(segs[(longest + i) % segs.size()]);
    rotated.push_back({0.5 * segs[longest].length_m, 0.0, 0.0});
    segs = rotated;
  }
  const Rigid2d origin = At(origin_s).T_world_vehicle;
  const int n = static_cast<int>(segs.size());
  // Transition lengths: lateral jerk v³ dκ/ds within the limit, capped by the neighbouring pieces.
  const double v3 = design_speed_mps * design_speed_mps * design_speed_mps;
  std::vector<double> trans(n, 0.0);  // trans[i]: between segs i and i + 1
  for (int i = 0; i + 1 < n; ++i) {
    const double dk = std::abs(segs[i + 1].k0_1pm - segs[i].k0_1pm);
    trans[i] = std::min(dk * v3 / max_lateral_jerk_mps3, 0.9 * std::min(segs[i].length_m, segs[i + 1].length_m));
  }
  std::vector<double> keep(n);  // each seg's length at constant curvature
  for (int attempt = 0;; ++attempt) {
    for (int i = 0; i < n; ++i) keep[i] = segs[i].length_m - 0.5 * (i > 0 ? trans[i - 1] : 0.0) - 0.5 * trans[i];
    // Every bend (a run of curved segs between two straights) moves its straights along their lines so it
    // ends on the original exit line: a u_in - b u_out = (nominal - eased displacement).
    double heading = origin.yaw_rad();
    bool ok = true;
    for (int f = 0; f < n;) {
      if (IsStraight(segs[f])) {
        heading += 0.0;
        ++f;
        continue;
      }
      int l = f;
      while (l + 1 < n && !IsStraight(segs[l + 1])) ++l;
      double turn = 0.0;
      for (int i = f; i <= l; ++i) turn += segs[i].k0_1pm * segs[i].length_m;
      if (f > 0 && l + 1 < n) {
        const Rigid2d in(Eigen::Vector2d::Zero(), heading);
        const Eigen::Vector2d u_in(std::cos(heading), std::sin(heading));
        const Eigen::Vector2d u_out(std::cos(heading + turn), std::sin(heading + turn));
        std::vector<Seg> nominal(segs.begin() + f, segs.begin() + l + 1), eased{{trans[f - 1], 0.0, segs[f].k0_1pm}};
        for (int i = f; i <= l; ++i) {
          eased.push_back({keep[i], segs[i].k0_1pm, segs[i].k0_1pm});
          eased.push_back({trans[i], segs[i].k0_1pm, segs[i + 1].k0_1pm});
        }
        const Eigen::Vector2d d_nominal =
            0.5 * trans[f - 1] * u_in + EndOf(in, nominal).translation() + 0.5 * trans[l] * u_out;
        const Eigen::Vector2d r = d_nominal - EndOf(in, eased).translation();
        const double det = -(u_in.x() * u_out.y() - u_in.y() * u_out.x());
        double a = 0.0, b = -r.dot(u_out);  // parallel legs: only along them (symmetric bends need no more)
        if (std::abs(det) > 1e-6) {
          a = (-r.x() * u_out.y() + u_out.x() * r.y()) / det;
          b = (u_in.x() * r.y() - u_in.y() * r.x()) / det;
        }
        keep[f - 1] += a;
        keep[l + 1] -= b;
      }
      heading += turn;
      f = l + 1;
    }
    for (int i = 0; i < n; ++i) {
      if (keep[i] < 0.0) {
        ok = false;
        if (i > 0) trans[i - 1] *= 0.7;
        trans[i] *= 0.7;
      }
    }
    if (ok || attempt > 40) break;
  }
  std::vector<Seg> eased;
  std::vector<double> centre_s{0.0};  // eased arc length of each junction's centre (and the ends)
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    s += 0.5 * (i > 0 ? trans[i - 1] : 0.0) + std::max(0.0, keep[i]) + 0.5 * trans[i];
    centre_s.push_back(s);
    if (keep[i] > 1e-9) eased.push_back({keep[i], segs[i].k0_1pm, segs[i].k0_1pm});
    if (trans[i] > 1e-9) eased.push_back({trans[i], segs[i].k0_1pm, segs[i + 1].k0_1pm});
  }
  Path out(origin);
  for (const Seg& e : eased) out.Clothoid(e.length_m, e.k0_1pm, e.k1_1pm);
  out.open_ = open_;
  if (open_) return out;
  // Start where the original start maps to (linearly between junction centres), splitting the piece there.
  double q = std::fmod(length_m_ - origin_s, length_m_);
  if (q < 0) q += length_m_;
  double s0 = 0.0, nominal = 0.0;
  for (int i = 0; i < n; ++i) {
    if (q <= nominal + segs[i].length_m || i + 1 == n) {
      s0 = centre_s[i] + (centre_s[i + 1] - centre_s[i]) * (q - nominal) / segs[i].length_m;
      break;
    }
    nominal += segs[i].length_m;
  }
  Path rebased(out.At(s0).T_world_vehicle);
  rebased.open_ = false;
  std::vector<Seg> head, tail;  // from s0 to the end, then from 0 to s0
  double at = 0.0;
  for (const Seg& e : eased) {
    const double rate = (e.k1_1pm - e.k0_1pm) / e.length_m;
    if (at + e.length_m <= s0) {
      tail.push_back(e);
    } else if (at >= s0) {
      head.push_back(e);
    } else {
      const double cut = s0 - at, k_cut = e.k0_1pm + rate * cut;
      tail.push_back({cut, e.k0_1pm, k_cut});
      head.push_back({e.length_m - cut, k_cut, e.k1_1pm});
    }
    at += e.length_m;
  }
  for (const Seg& e : head) rebased.Clothoid(e.length_m, e.k0_1pm, e.k1_1pm);
  for (const Seg& e : tail) if (e.length_m > 1e-9) rebased.Clothoid(e.length_m, e.k0_1pm, e.k1_1pm);
  return rebased;
}

}  // namespace fleetslam::sim
