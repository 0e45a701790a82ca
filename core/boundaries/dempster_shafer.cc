#include "core/boundaries/dempster_shafer.h"

#include <cmath>

namespace fleetslam {

BoundaryMass Combine(const BoundaryMass& a, const BoundaryMass& b, double* conflict) {
  // Intersections: C1 n C1 = C1 n U = U n C1 = C1; C2 likewise; U n U = U; C1 n C2 = {}.
  const double k = a.boundary * b.not_boundary + a.not_boundary * b.boundary;
  if (conflict) *conflict = k;
  if (k >= 1.0 - 1e-12) {
    if (conflict) *conflict = 1.0;
    return BoundaryMass::Vacuous();
  }
  const double norm = 1.0 / (1.0 - k);
  BoundaryMass m;
  m.boundary = norm * (a.boundary * b.boundary + a.boundary * b.unknown + a.unknown * b.boundary);
  m.not_boundary = norm * (a.not_boundary * b.not_boundary + a.not_boundary * b.unknown + a.unknown * b.not_boundary);
  m.unknown = norm * a.unknown * b.unknown;
  return m;
}

BoundaryDecision Decide(const BoundaryMass& m) {
  if (m.unknown >= m.boundary && m.unknown >= m.not_boundary) return BoundaryDecision::kUnknown;
  return m.boundary > m.not_boundary ? BoundaryDecision::kBoundary : BoundaryDecision::kNotBoundary;
}

double TrapezoidSupport(double error, double tolerance, double threshold) {
  const double e = std::abs(error);
  if (e <= tolerance) return 1.0;
  if (e > threshold || threshold <= tolerance) return 0.0;
  return (threshold - e) / (threshold - tolerance);
}

}  // namespace fleetslam
