// Dempster-Shafer evidence for one road-boundary candidate (seed 002 sections 3.2 and 5).
//
// The frame of discernment is {C1 = road boundary, C2 = not a boundary}; a mass function assigns belief to
// C1, C2 and to their union C1 u C2 (ignorance), summing to 1 (eq. 1). Sources are combined with Dempster's
// rule (eq. 4-5):
//
//   m(S) = sum_{S1 n S2 = S} m1(S1) m2(S2) / (1 - K),   K = sum_{S1 n S2 = {}} m1(S1) m2(S2)
//
// and the decision is the hypothesis of largest combined mass (eq. 6).
#pragma once

namespace fleetslam {

struct BoundaryMass {
  double boundary = 0.0;      // m(C1)
  double not_boundary = 0.0;  // m(C2)
  double unknown = 1.0;       // m(C1 u C2)

  static BoundaryMass Vacuous() { return {0.0, 0.0, 1.0}; }
  // Table 1's columns: a source either splits its doubt between C2 and C1 u C2 (direction, width:
  // "other objects may have the same direction") or gives it all to C2 (color, Kalman variations).
  static BoundaryMass Decisive(double p) { return {p, 1.0 - p, 0.0}; }
  static BoundaryMass Hedged(double p) { return {p, 0.5 * (1.0 - p), 0.5 * (1.0 - p)}; }
};

enum class BoundaryDecision { kBoundary, kNotBoundary, kUnknown };

// Dempster's rule for two sources. `conflict` (optional) receives K. When the sources contradict each other
// completely (K = 1) the rule is undefined: the result is vacuous and K = 1.
BoundaryMass Combine(const BoundaryMass& a, const BoundaryMass& b, double* conflict = nullptr);

// Eq. (6): the hypothesis with the largest mass (ties go to the less committal answer).
BoundaryDecision Decide(const BoundaryMass& m);

// The support of seed 002 eq. 23-27: 1 when |error| <= tolerance, falling linearly to 0 at `threshold`.
double TrapezoidSupport(double error, double tolerance, double threshold);

}  // namespace fleetslam
