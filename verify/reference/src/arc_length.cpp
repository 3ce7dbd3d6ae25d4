#include "nurbs_verify/arc_length.hpp"

#include <algorithm>

#include <boost/math/quadrature/gauss_kronrod.hpp>

namespace nurbs_verify {
namespace {

Real speed(const ReferenceCurve& curve, const Real& u) {
  RealVec3 c, d;
  curve.point_and_tangent(u, c, d);
  return sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
}

using Rule = boost::math::quadrature::gauss_kronrod<Real, 31>;

/// G15/K31 on [a, b] alone: the Kronrod value, and |K31 - G15| as its error. Boost reports
/// that error for the rule on [-1, 1], before the change of variable, so it is scaled here by
/// (b - a) / 2; unscaled it grew as 1 / (knot span) and knots scaled by 1e-20 never converged
/// (ReferenceTruth.ArcLengthDoesNotDependOnTheScaleOfTheKnots).
template <class F>
ArcLength kronrod_piece(const F& f, const Real& a, const Real& b) {
  ArcLength piece{Real(0), Real(0), 1};
  piece.length = Rule::integrate(f, a, b, 0, Real(0), &piece.error_estimate);
  piece.error_estimate *= (b - a) / 2;
  return piece;
}

/// Noise of |C'| in 50 digits: below this relative error a piece is resolved, and what is
/// left is rounding (cancellation in the rational derivative (A' - w'C) / w, the node
/// position mean + scale * x on a short piece far from u = 0), not an unresolved feature.
const Real kQuadratureNoiseBound("1e-30");

/// Pieces one breakpoint interval may be cut into: bounds the cost of a step whatever the
/// curve (the error estimate says how far it got).
constexpr int kMaxPieces = 1 << 13;

/// Adaptive bisection of [a, b], already integrated as `whole`, until each piece's error is
/// below kArcLengthTolerance of its length. Boost's own recursion bisects while the error
/// is above the tolerance, and the error cannot fall below the noise of |C'| itself: on a
/// curve with weights 1e-3 next to 1e3 that noise sits near 1e-36 of the length, the
/// recursion filled all 2^20 pieces of its depth and a step took minutes (nurbs-stress seed
/// 2 case 10439). Here a piece already within kQuadratureNoiseBound whose halves together are
/// not 4 times more accurate is at the noise floor: the halves' sum is kept, with their error.
/// Above the bound an error that does not shrink is an unresolved feature (a pole of the
/// rational |C'| just outside the piece keeps its error for log2(width / distance) halvings),
/// and bisection goes on, down to 2^-kMaxBisections of the piece.
template <class F>
ArcLength refine(const F& f, const Real& a, const Real& b, const ArcLength& whole, int depth, int& budget) {
  const Real scale = abs(whole.length);
  if (depth == 0 || budget <= 0 || whole.error_estimate <= kArcLengthTolerance * scale ||
      whole.error_estimate <= kArcLengthAbsoluteToleranceMm)
    return whole;
  const Real mid = (a + b) / 2;
  const ArcLength left = kronrod_piece(f, a, mid), right = kronrod_piece(f, mid, b);
  --budget;
  const Real halves_error = left.error_estimate + right.error_estimate;
  if (whole.error_estimate <= kQuadratureNoiseBound * scale && !(halves_error < whole.error_estimate / 4))
    return {left.length + right.length, halves_error, 2};
  const ArcLength l = refine(f, a, mid, left, depth - 1, budget), r = refine(f, mid, b, right, depth - 1, budget);
  return {l.length + r.length, l.error_estimate + r.error_estimate, l.pieces + r.pieces};
}

constexpr int kMaxBisections = 40;

/// A degree-1 span is a straight segment run monotonically from end to end, weights or not
/// (P&T eq. 4.2 with p = 1 and w > 0): its arc is the chord, exactly, in two evaluations
/// (ReferenceTruth.APolylinesLengthIsItsChordsExactly).
ArcLength straight_piece(const ReferenceCurve& curve, const Real& a, const Real& b) {
  const RealVec3 p = curve.point(a), q = curve.point(b);
  const Real dx = q.x - p.x, dy = q.y - p.y, dz = q.z - p.z;
  return {sqrt(dx * dx + dy * dy + dz * dz), Real(0), 1};
}

}  // namespace

ArcLength arc_length(const ReferenceCurve& curve, const Real& a, const Real& b) {
  ArcLength total{Real(0), Real(0)};
  if (!(b > a)) return total;
  if (curve.is_closed_helix()) return {curve.helix_length(a, b), Real(0), 1};  // no quadrature: its closed form
  const auto& bp = curve.breakpoints();
  Real lo = a;
  auto it = std::upper_bound(bp.begin(), bp.end(), a);
  while (lo < b) {
    const Real hi = (it != bp.end() && *it < b) ? *it : b;
    // Evaluate strictly inside [lo, hi] (Kronrod nodes never touch the ends), so a knot's
    // one-sided derivatives are never mixed.
    const auto f = [&](const Real& u) { return speed(curve, u); };
    int budget = kMaxPieces;
    const ArcLength piece = curve.degree() == 1 ? straight_piece(curve, lo, hi)
                                                : refine(f, lo, hi, kronrod_piece(f, lo, hi), kMaxBisections, budget);
    total.length += piece.length;
    total.error_estimate += piece.error_estimate;
    total.pieces += piece.pieces;
    lo = hi;
    if (it != bp.end()) ++it;
  }
  return total;
}

ArcLength curve_length(const ReferenceCurve& curve) {
  if (const auto& known = curve.whole_length()) return {known->length, known->error_estimate, known->pieces};
  ArcLength total{Real(0), Real(0)};
  const auto& bp = curve.breakpoints();
  const bool in_one = curve.degree() == 1 || curve.is_closed_helix();  // chords, a closed form: nothing to cut
  if (in_one) total = arc_length(curve, curve.u_begin(), curve.u_end());
  for (std::size_t i = 0; !in_one && i + 1 < bp.size(); ++i)
    for (int k = 0; k < kLengthPiecesPerSpan; ++k) {
      const Real a = bp[i] + (bp[i + 1] - bp[i]) * k / kLengthPiecesPerSpan;
      const Real b =
          k + 1 == kLengthPiecesPerSpan ? bp[i + 1] : bp[i] + (bp[i + 1] - bp[i]) * (k + 1) / kLengthPiecesPerSpan;
      const ArcLength piece = arc_length(curve, a, b);
      total.length += piece.length;
      total.error_estimate += piece.error_estimate;
      total.pieces += piece.pieces;
    }
  curve.remember_whole_length({total.length, total.error_estimate, total.pieces});
  return total;
}

Real parameter_at_arc_length(const ReferenceCurve& curve, const Real& a, const Real& s) {
  const Real end = curve.u_end();
  Real sp = speed(curve, a);
  Real u = sp > 0 ? a + s / sp : a;
  for (int iter = 0; iter < 60; ++iter) {
    u = std::clamp(u, a, end);
    const Real f = arc_length(curve, a, u).length - s;
    const Real df = speed(curve, u);
    if (df == 0) break;
    const Real step = f / df;
    u -= step;
    if (abs(step) <= abs(u) * Real("1e-45")) break;
  }
  return std::clamp(u, a, end);
}

}  // namespace nurbs_verify
