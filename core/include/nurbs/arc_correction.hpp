#pragma once
// Corrects a predicted parameter step so the step's arc length is exactly the planned
// V T: Newton's method on L(u) - V T = 0, L the arc length from u_k (5-point
// Gauss-Legendre per knot span, in the scalar type), L'(u) = |C'(u)|. Used by the
// predictor-corrector and chord-exact variants. Bounded (two Newton steps, ten where the
// prediction needed a safeguard, at most kArcMaxSteps until converged; one quadrature per
// span crossed each), allocation-free, noexcept.

#include <cmath>
#include <cstddef>
#include <vector>

#include "nurbs/arc_bound.hpp"
#include "nurbs/arc_screen.hpp"
#include "nurbs/knot_span.hpp"
#include "nurbs/period.hpp"
#include "nurbs/span_polynomials.hpp"

namespace nurbs {

/// Newton steps of the correction. From the second-order Taylor prediction (relative arc
/// error ~1e-2 at worst on the bundled curves) two steps reach ~1e-8 or better.
inline constexpr int kArcNewtonSteps = 2;
/// Steps once the prediction needed a safeguard (bisection halves the bracket each time).
inline constexpr int kArcSafeguardedSteps = 10;
/// Residual |L - V T| / (V T) at the last evaluated step below which the final Newton step
/// is trusted (it squares the residual); above it the iteration goes on, to kArcMaxSteps.
inline constexpr double kArcTrustedResidual = 1e-3;
/// Hard bound on the steps of one correction (bisection alone narrows the bracket by 2^-48).
inline constexpr int kArcMaxSteps = 48;

/// What arc_length_gauss_legendre's nodes see by default: nothing.
struct IgnoreNodeSpeeds {
  template <class Scalar>
  void operator()(const Scalar&) const noexcept {}
};

/// Arc length of C over [a, b] (a <= b, a in knot span `span`), mm: 5-point
/// Gauss-Legendre on each knot span the interval touches; `seen` gets |C'| at every node.
template <class Scalar, class SeeSpeed = IgnoreNodeSpeeds>
Scalar arc_length_gauss_legendre(const SpanPolynomials<Scalar>& poly, const std::vector<Scalar>& U,
                                 std::size_t last_span, std::size_t span, const Scalar& a, const Scalar& b,
                                 SeeSpeed&& seen = {}) noexcept {
  // Nodes and weights on [-1, 1] (Abramowitz & Stegun 25.4.30).
  static constexpr double kNode[5] = {0.0, -0.5384693101056830910, 0.5384693101056830910, -0.9061798459386639928,
                                      0.9061798459386639928};
  static constexpr double kWeight[5] = {0.5688888888888888889, 0.4786286704993664680, 0.4786286704993664680,
                                        0.2369268850561890875, 0.2369268850561890875};
  using std::sqrt;
  Scalar total(0);
  Scalar lo = a;
  while (lo < b) {
    while (span < last_span && !(lo < U[span + 1])) ++span;
    const Scalar hi = (span < last_span && U[span + 1] < b) ? U[span + 1] : b;
    const Scalar half = (hi - lo) * Scalar(0.5), mid = (hi + lo) * Scalar(0.5);
    Scalar piece(0);
    for (int i = 0; i < 5; ++i) {
      const Scalar speed = poly.speed(mid + half * Scalar(kNode[i]), span);
      seen(speed);
      piece += Scalar(kWeight[i]) * speed;
    }
    total += piece * half;
    lo = hi;
    if (span == last_span) break;
  }
  return total;
}

/// A corrected step whose arc bound exceeds this x its planned arc had its quadrature miss part
/// of the arc (a curl, a spike of |C'| between the five nodes); an ordinary step's polygon
/// exceeds its arc by about phi^2 / 12, phi the angle the step turns (dimensionless).
inline constexpr double kArcQuadratureTrust = 1.5;
/// Pieces the resolved arc length splits a step into at most (each a Gauss-Legendre rule and
/// its control polygon).
inline constexpr int kArcMaxPieces = 64;
/// A piece is resolved once its arc's bracket [chord, polygon] is this narrow (dimensionless).
inline constexpr double kArcPieceResolution = 1e-4;
/// A resolved correction holds its arc when within this of it (dimensionless); else it says so.
inline constexpr double kArcHeldResidual = 1e-2;

/// Arc length of C over [a, b] where five nodes may not see it: each span's piece halved (at
/// most kArcMaxPieces in all, depth first) until its bracket [chord, control polygon] is within
/// kArcPieceResolution, each piece by 5-point Gauss-Legendre clamped to its bracket. `resolved`
/// is cleared where the budget ran out.
template <class Scalar>
Scalar arc_length_resolved(const SpanPolynomials<Scalar>& poly, const std::vector<Scalar>& U, std::size_t last_span,
                           std::size_t span, const Scalar& a, const Scalar& b, bool& resolved) noexcept {
  using std::max;
  using std::min;
  struct Piece {
    Scalar lo, hi;
  };
  Scalar total(0);
  int budget = kArcMaxPieces;
  Scalar lo_span = a;
  while (lo_span < b) {
    while (span < last_span && !(lo_span < U[span + 1])) ++span;
    const Scalar hi_span = (span < last_span && U[span + 1] < b) ? U[span + 1] : b;
    Piece stack[kArcMaxPieces + 1];
    int top = 0;
    stack[top++] = {lo_span, hi_span};
    while (top > 0) {
      const Piece q = stack[--top];
      const Scalar upper = piece_polygon_length<EdgeNorm::kEuclidean>(poly, span, q.lo, q.hi);
      const Scalar lower = norm(poly.derivatives(q.hi, span)[0] - poly.derivatives(q.lo, span)[0]);
      const bool narrow = upper - lower <= Scalar(kArcPieceResolution) * upper;
      const Scalar mid = (q.lo + q.hi) * Scalar(0.5);
      if (!narrow && budget > 0 && top + 2 <= kArcMaxPieces && mid > q.lo && mid < q.hi) {
        --budget;
        stack[top++] = {mid, q.hi};
        stack[top++] = {q.lo, mid};
        continue;
      }
      if (!narrow) resolved = false;
      const Scalar quadrature = arc_length_gauss_legendre(poly, U, span, span, q.lo, q.hi);
      total += min(max(quadrature, lower), upper);
    }
    lo_span = hi_span;
    if (span == last_span) break;
  }
  return total;
}

/// The step du from u_k (in span `span`) corrected so that the arc length is `arc` (mm).
/// Returns the prediction unchanged where the correction cannot improve it (|C'| = 0).
///
/// Safeguarded Newton, since plain Newton jumps between spans whose |C'| differs by orders
/// (StressRegression.ArcCorrectionAcrossSpansOfVeryDifferentSpeedKeepsTheFeed): the step
/// stays within (0, u_end - u_k] (the last span's polynomial beyond u_end is no part of the
/// curve), every evaluated step narrows a bracket [lo, hi] of the root, and a Newton step
/// that leaves it is replaced by the bisection of the bracket.
///
/// Converged, not just counted: the iteration stops only once the last evaluated residual
/// is below kArcTrustedResidual and the step taken from it was Newton's; on ordinary periods
/// that holds after kArcNewtonSteps, at no extra cost
/// (StressRegression.ArcCorrectorConvergesWhereTheArcLiesInASliverAtTheStepsEnd).
template <class Scalar, class ArcLength>
NURBS_ALWAYS_INLINE Scalar newton_on_arc(const SpanPolynomials<Scalar>& poly, const std::vector<Scalar>& U, int degree,
                                         std::size_t last_span, const Scalar& u_k, std::size_t span, Scalar du,
                                         const Scalar& arc, ArcLength&& arc_length) noexcept {
  using std::sqrt;
  const Scalar rest = U[last_span + 1] - u_k;  // the step to u_end
  Scalar lo(0), hi = rest;
  // Two Newton steps where the prediction is good; where it had to be safeguarded (past
  // u_end, or a Newton step outside the bracket), up to kArcSafeguardedSteps.
  int steps = kArcNewtonSteps;
  if (!(du < rest)) du = rest, steps = kArcSafeguardedSteps;
  using std::abs;
  Vec3<Scalar> start;  // C(u_k), evaluated only if a chord is needed
  bool have_start = false;
  for (int iter = 0; iter < steps; ++iter) {
    const Scalar u = u_k + du;
    const std::size_t s = find_span(U, degree, u, span);
    Scalar length = arc_length(u);
    // An arc is never shorter than its chord: where the iteration is safeguarded and five
    // Gauss-Legendre nodes find the step short (they can miss a sharp peak of |C'|), the
    // chord takes its place if it is longer
    // (StressRegression.StepsIntoAnEndWhereCPrimeVanishesAfterASpeedPeakKeepTheirArcAndFeed).
    if (length < arc && !(steps < kArcSafeguardedSteps)) {
      if (!have_start) start = poly.derivatives(u_k, span)[0], have_start = true;
      const Scalar chord = norm(poly.derivatives(u, s)[0] - start);
      if (chord > length) length = chord;
    }
    const Scalar speed = poly.speed(u, s);
    if (length < arc) {
      if (du == rest) break;  // the curve ends within this arc
      lo = du;
    } else {
      hi = du;
    }
    // Where the step ends on a stationary span (C' = 0) Newton has no slope: bisect the bracket
    // (StressRegression.ALookaheadStepEndingOnAStationarySpanHoldsItsArc).
    const Scalar next = speed > Scalar(0) ? du - (length - arc) / speed : Scalar(-1);
    const bool newton = next > Scalar(0) && next >= lo && next <= hi;  // a converged step sits on the bracket
    if (newton) {
      du = next;
    } else {
      du = (lo + hi) * Scalar(0.5);
      if (steps < kArcSafeguardedSteps) steps = kArcSafeguardedSteps;
    }
    // The last planned step ends the iteration only if it was Newton's from a small residual.
    if (iter + 1 == steps && !(newton && abs(length - arc) <= Scalar(kArcTrustedResidual) * arc)) steps = kArcMaxSteps;
  }
  return du;
}

/// The correction again on the resolved arc length (the cold half of correct_step_to_arc).
template <class Scalar>
NURBS_COLD Scalar resolved_correction(const SpanPolynomials<Scalar>& poly, const std::vector<Scalar>& U, int degree,
                                      std::size_t last_span, const Scalar& u_k, std::size_t span, const Scalar& du,
                                      const Scalar& arc, std::uint32_t& flags) noexcept {
  bool resolved = true;
  const Scalar out = newton_on_arc(poly, U, degree, last_span, u_k, span, du, arc, [&](const Scalar& u) {
    return arc_length_resolved(poly, U, last_span, span, u_k, u, resolved);
  });
  // Held where the resolved arc is within kArcHeldResidual of the plan, or shorter at the curve's end.
  const Scalar length = arc_length_resolved(poly, U, last_span, span, u_k, u_k + out, resolved);
  const bool at_end = !(u_k + out < U[last_span + 1]);
  const bool held =
      length <= arc * Scalar(1 + kArcHeldResidual) && (at_end || length >= arc * Scalar(1 - kArcHeldResidual));
  if (!resolved || !held) flags |= kFlagArcUnresolved;
  return out;
}

/// A corrected step the screen did not clear: trusted if its polygon is within kArcQuadratureTrust
/// x arc (L1, then Euclidean), else corrected again on the resolved arc length.
template <class Scalar>
NURBS_COLD Scalar polygon_checked_correction(const SpanPolynomials<Scalar>& poly, const std::vector<Scalar>& U,
                                             int degree, std::size_t last_span, const Scalar& u_k, std::size_t span,
                                             const Scalar& predicted, const Scalar& du, const Scalar& arc,
                                             std::uint32_t& flags) noexcept {
  const Scalar trusted = Scalar(kArcQuadratureTrust) * arc;
  if (!(arc_upper_bound<EdgeNorm::kL1>(poly, U, last_span, span, u_k, u_k + du) > trusted)) return du;
  if (!(arc_upper_bound<EdgeNorm::kEuclidean>(poly, U, last_span, span, u_k, u_k + du) > trusted)) return du;
  return resolved_correction(poly, U, degree, last_span, u_k, span, predicted, arc, flags);
}

/// Newton with 5-point Gauss-Legendre per span; where the corrected step's arc bound exceeds
/// kArcQuadratureTrust x arc, again on the resolved arc length, and a step that still misses its
/// arc by over kArcHeldResidual raises kFlagArcUnresolved in `flags`
/// (ArcBound.NoPeriodCutsTheCurlOffTheCurve). The screen (arc_screen.hpp, with the speed
/// |C'(u_k)|) clears the ordinary period before any polygon is built.
template <class Scalar>
NURBS_ALWAYS_INLINE Scalar correct_step_to_arc(const SpanPolynomials<Scalar>& poly, const ArcScreen<Scalar>& screen,
                                               const std::vector<Scalar>& U, int degree, std::size_t last_span,
                                               const Scalar& u_k, std::size_t span, const Scalar& speed_k, Scalar du,
                                               const Scalar& arc, std::uint32_t& flags) noexcept {
  const Scalar predicted = du;
  du = newton_on_arc(poly, U, degree, last_span, u_k, span, du, arc,
                     [&](const Scalar& u) { return arc_length_gauss_legendre(poly, U, last_span, span, u_k, u); });
  const Scalar trusted = Scalar(kArcQuadratureTrust) * arc;
  if (screen.within(span, find_span(U, degree, u_k + du, span), speed_k, du, trusted)) return du;
  return polygon_checked_correction(poly, U, degree, last_span, u_k, span, predicted, du, arc, flags);
}

}  // namespace nurbs
