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

}  // namespace

ArcLength arc_length(const ReferenceCurve& curve, const Real& a, const Real& b) {
  ArcLength total{Real(0), Real(0)};
  if (!(b > a)) return total;
  const auto& bp = curve.breakpoints();
  Real lo = a;
  auto it = std::upper_bound(bp.begin(), bp.end(), a);
  while (lo < b) {
    const Real hi = (it != bp.end() && *it < b) ? *it : b;
    // Evaluate strictly inside [lo, hi] (Kronrod nodes never touch the ends), so a knot's
    // one-sided derivatives are never mixed.
    Real err(0);
    const Real piece = boost::math::quadrature::gauss_kronrod<Real, 31>::integrate(
        [&](const Real& u) { return speed(curve, u); }, lo, hi, 20, kArcLengthTolerance, &err);
    total.length += piece;
    total.error_estimate += err;  // absolute estimate (Boost compares it with tol * L1)
    lo = hi;
    if (it != bp.end()) ++it;
  }
  return total;
}

ArcLength curve_length(const ReferenceCurve& curve) {
  ArcLength total{Real(0), Real(0)};
  const auto& bp = curve.breakpoints();
  for (std::size_t i = 0; i + 1 < bp.size(); ++i)
    for (int k = 0; k < kLengthPiecesPerSpan; ++k) {
      const Real a = bp[i] + (bp[i + 1] - bp[i]) * k / kLengthPiecesPerSpan;
      const Real b = k + 1 == kLengthPiecesPerSpan ? bp[i + 1] : bp[i] + (bp[i + 1] - bp[i]) * (k + 1) / kLengthPiecesPerSpan;
      const ArcLength piece = arc_length(curve, a, b);
      total.length += piece.length;
      total.error_estimate += piece.error_estimate;
    }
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
