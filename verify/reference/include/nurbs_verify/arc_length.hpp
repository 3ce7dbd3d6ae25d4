#pragma once
// True arc length by adaptive Gauss-Kronrod (G15/K31) quadrature of |C'(u)| in 50-digit arithmetic,
// split at the knots (|C'| is analytic inside a span, only C^(p-m) across a knot of
// multiplicity m).

#include "nurbs_verify/real.hpp"
#include "nurbs_verify/reference_curve.hpp"

namespace nurbs_verify {

/// Relative tolerance of the quadrature. 1e-40 is reachable at 50 digits on ordinary curves
/// (1e-46 never is) and is 24 orders below a double's epsilon. Where the rounding noise of
/// |C'| is above it (weights 1e-3 next to 1e3), bisection stops at that noise floor, at most
/// 1e-30 (arc_length.cpp); the error estimate says what was reached.
inline const Real kArcLengthTolerance("1e-40");
/// Absolute tolerance beside it, mm: a piece of a curve whose points coincide has a speed of
/// pure rounding noise, whose relative error never shrinks; below this it is an answer (zero
/// length), not a refinement to the budget (ReferenceTruth.ACurveOfCoincidentPointsHasNoLengthAtOnce).
inline const Real kArcLengthAbsoluteToleranceMm("1e-40");

struct ArcLength {
  Real length;          ///< mm
  Real error_estimate;  ///< the quadrature's own error estimate, mm
  long pieces = 0;      ///< G15/K31 pieces summed (the cost: 31 evaluations of |C'| each)
};

/// Length of C over [a, b] (a <= b), mm. Meant for pieces of a few periods: a long
/// interval is better split first (curve_length does).
ArcLength arc_length(const ReferenceCurve& curve, const Real& a, const Real& b);

/// Length of the whole curve, mm: every span cut into kLengthPiecesPerSpan equal pieces,
/// each integrated by arc_length.
inline constexpr int kLengthPiecesPerSpan = 64;
ArcLength curve_length(const ReferenceCurve& curve);

/// The parameter u >= a at which the arc length from a reaches s (mm), by Newton's method
/// on the quadrature (|C'| is the derivative); clamped to u_end.
Real parameter_at_arc_length(const ReferenceCurve& curve, const Real& a, const Real& s);

}  // namespace nurbs_verify
