#pragma once
// Point and derivatives of a NURBS curve: basis-function derivatives (P&T A2.3) applied to
// the homogeneous control points, then the rational quotient rule (P&T A4.2,
// RatCurveDerivs, eq. 4.8). The paper evaluates the point by de Boor's algorithm; the two
// are mathematically the same, and the independent reference in verify/ uses de Boor, so
// a slip in either shows up as a disagreement.

#include <array>
#include <cstddef>

#include "nurbs/basis_functions.hpp"
#include "nurbs/knot_span.hpp"
#include "nurbs/nurbs_curve.hpp"
#include "nurbs/vec3.hpp"

namespace nurbs {

/// d[k] = C^(k)(u) in mm / (parameter unit)^k, k = 0..Order.
template <int Order, class Scalar>
using Derivatives = std::array<Vec3<Scalar>, Order + 1>;

/// C and its derivatives up to Order at u, in the given knot span (from find_span).
/// u outside the domain evaluates the polynomial piece of the end span (no clamping).
template <int Order, class Scalar>
Derivatives<Order, Scalar> derivatives_in_span(const NurbsCurve<Scalar>& curve, const Scalar& u,
                                               std::size_t span) noexcept {
  static_assert(Order >= 0 && Order <= kMaxDerivative, "the binomial table below covers C..C'''");
  const int p = curve.degree();
  BasisDerivatives<Order, Scalar> N;
  basis_derivatives<Order>(curve.knots(), p, span, u, N);
  const auto& Pw = curve.weighted_points();
  // A^(k) = sum_j N^(k)_j w_j P_j and w^(k) = sum_j N^(k)_j w_j (P&T eq. 4.7).
  std::array<Vec3<Scalar>, Order + 1> A;
  std::array<Scalar, Order + 1> w;
  for (int k = 0; k <= Order; ++k) {
    Vec3<Scalar> a;
    Scalar ww(0);
    for (int j = 0; j <= p; ++j) {
      const auto& q = Pw[span - static_cast<std::size_t>(p) + static_cast<std::size_t>(j)];
      a += q.wp * N[k][j];
      ww += q.w * N[k][j];
    }
    A[k] = a;
    w[k] = ww;
  }
  // C^(k) = (A^(k) - sum_{i=1..k} binom(k,i) w^(i) C^(k-i)) / w (P&T eq. 4.8, A4.2).
  constexpr int kBinomial[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};
  Derivatives<Order, Scalar> C;
  for (int k = 0; k <= Order; ++k) {
    Vec3<Scalar> v = A[k];
    for (int i = 1; i <= k; ++i) v -= C[k - i] * (Scalar(kBinomial[k][i]) * w[i]);
    C[k] = v * (Scalar(1) / w[0]);
  }
  return C;
}

/// C and its derivatives up to Order at u (span found by P&T A2.1).
template <int Order, class Scalar>
Derivatives<Order, Scalar> derivatives(const NurbsCurve<Scalar>& curve, const Scalar& u) noexcept {
  return derivatives_in_span<Order>(curve, u, find_span(curve.knots(), curve.degree(), u));
}

/// The point C(u) in mm.
template <class Scalar>
Vec3<Scalar> point(const NurbsCurve<Scalar>& curve, const Scalar& u) noexcept {
  return derivatives<0>(curve, u)[0];
}

}  // namespace nurbs
