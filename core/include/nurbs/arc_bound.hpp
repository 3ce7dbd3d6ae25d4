#pragma once
// An upper bound on the arc of C between two parameters, cheap enough for every period.
//
// Over [a, b] inside one knot span C is a rational Bezier piece of degree p whose weights are
// positive. Its control polygon is never shorter than the piece: rational de Casteljau
// subdivision (de Casteljau, P&T A1.5, on the homogeneous points) replaces the projected points by
// convex combinations of neighbours, which by the triangle inequality never lengthens the
// polygon, and the polygons of repeated subdivision converge to the curve. Hence
//   arc(a, b) <= sum_i |P_{i+1} - P_i|_2 <= sum_i |P_{i+1} - P_i|_1.
// The L1 sum needs no square root: it is the every-period screen, and the Euclidean sum is
// computed only where the screen exceeds the bound (an ordinary period's L1 sum is at most
// sqrt(3) of its V_k T, below the bound of 2).
//
// The piece's points come from the span's Taylor coefficients (span_polynomials.hpp): shifted
// from the span's midpoint to t0 = a - m by synthetic division, scaled to s = (u - a)/(b - a)
// in [0, 1] (b_j = c_j h^j, h = b - a), and converted from the power basis to Bernstein form:
//   Q_{i+1} - Q_i = sum_{j=1}^{i+1} C(i, j-1) b_j / C(p, j).
// On a rational piece an edge is P_{i+1} - P_i = (dX_i w_i - X_i dw_i) / (w_i w_{i+1}),
// (X_i, w_i) = Q_i, so no point's position is subtracted from its neighbour's.
//
// The batched SIMD kernel (core/src/batched_kernel.cc) repeats the screen's operation order.

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "nurbs/inline.hpp"
#include "nurbs/limits.hpp"
#include "nurbs/span_polynomials.hpp"

namespace nurbs {

namespace detail {
constexpr double binomial(int n, int k) {
  double c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}
/// 1 / C(p, j), j = 0..p, for every degree p <= kMaxDegree.
struct InverseBinomials {
  double v[kMaxDegree + 1][kMaxDegree + 1] = {};
  constexpr InverseBinomials() {
    for (int p = 0; p <= kMaxDegree; ++p)
      for (int j = 0; j <= p; ++j) v[p][j] = 1.0 / binomial(p, j);
  }
};
inline constexpr InverseBinomials kInverseBinomials{};
}  // namespace detail

/// How the length of a polygon's edge is measured.
enum class EdgeNorm { kL1, kEuclidean };

/// Length of the control polygon of C's piece over [a, b], both in knot span `span`
/// (P = 0: the runtime degree; Rational = false: every weight is 1).
template <int P, bool Rational, EdgeNorm Norm, class Scalar>
NURBS_ALWAYS_INLINE Scalar piece_polygon_length(const SpanPolynomials<Scalar>& poly, std::size_t span, const Scalar& a,
                                                const Scalar& b) noexcept {
  using std::abs;
  using std::sqrt;
  const int p = P > 0 ? P : poly.degree();
  std::array<std::array<Scalar, 4>, kMaxDegree + 1> c;
  for (int k = 0; k <= p; ++k) c[k] = poly.coefficient(span, k);
  const Scalar t0 = a - poly.origin(span);
  // Synthetic division: c_j becomes the j-th Taylor coefficient at t0.
  for (int i = 0; i < p; ++i)
    for (int k = p - 1; k >= i; --k)
      for (int m = 0; m < 4; ++m) c[k][m] = c[k][m] + c[k + 1][m] * t0;
  // b_j / C(p, j) = c_j h^j / C(p, j).
  const Scalar h = b - a;
  Scalar power = h;
  for (int j = 1; j <= p; ++j) {
    const Scalar scale = power * Scalar(detail::kInverseBinomials.v[p][j]);
    for (int m = 0; m < 4; ++m) c[j][m] = c[j][m] * scale;
    power = power * h;
  }
  Scalar length(0);
  std::array<Scalar, 4> q = c[0];  // Q_i
  for (int i = 0; i < p; ++i) {
    std::array<Scalar, 4> dq = c[1];  // Q_{i+1} - Q_i = sum_{j=1}^{i+1} C(i, j-1) b_j / C(p, j)
    for (int j = 2; j <= i + 1; ++j) {
      const Scalar n = Scalar(detail::binomial(i, j - 1));
      for (int m = 0; m < 4; ++m) dq[m] = dq[m] + c[j][m] * n;
    }
    Scalar e[3];
    if constexpr (Rational) {
      const Scalar w_next = q[3] + dq[3];
      const Scalar inv = Scalar(1) / (q[3] * w_next);
      for (int m = 0; m < 3; ++m) e[m] = (dq[m] * q[3] - q[m] * dq[3]) * inv;
      for (int m = 0; m < 3; ++m) q[m] = q[m] + dq[m];
      q[3] = w_next;
    } else {
      for (int m = 0; m < 3; ++m) e[m] = dq[m];
    }
    if constexpr (Norm == EdgeNorm::kL1)
      length = length + (abs(e[0]) + abs(e[1]) + abs(e[2]));
    else
      length = length + sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  }
  return length;
}

/// piece_polygon_length with the degree and the curve's kind picked at run time.
template <EdgeNorm Norm, class Scalar>
Scalar piece_polygon_length(const SpanPolynomials<Scalar>& poly, std::size_t span, const Scalar& a,
                            const Scalar& b) noexcept {
  auto by_degree = [&](auto rational) {
    constexpr bool kRational = decltype(rational)::value;
    switch (poly.degree()) {
      case 1: return piece_polygon_length<1, kRational, Norm>(poly, span, a, b);
      case 2: return piece_polygon_length<2, kRational, Norm>(poly, span, a, b);
      case 3: return piece_polygon_length<3, kRational, Norm>(poly, span, a, b);
      case 4: return piece_polygon_length<4, kRational, Norm>(poly, span, a, b);
      case 5: return piece_polygon_length<5, kRational, Norm>(poly, span, a, b);
      default: return piece_polygon_length<0, kRational, Norm>(poly, span, a, b);
    }
  };
  return poly.rational() ? by_degree(std::true_type{}) : by_degree(std::false_type{});
}

/// An upper bound on the arc of C over [a, b] (a <= b, a in knot span `span`, last_span = n),
/// mm: the control polygons of the pieces on each knot span the interval touches. Bounded by
/// the number of spans; empty spans are passed over.
template <EdgeNorm Norm, class Scalar>
Scalar arc_upper_bound(const SpanPolynomials<Scalar>& poly, const std::vector<Scalar>& U, std::size_t last_span,
                       std::size_t span, const Scalar& a, const Scalar& b) noexcept {
  Scalar total(0);
  Scalar lo = a;
  while (lo < b) {
    while (span < last_span && !(lo < U[span + 1])) ++span;
    const Scalar hi = (span < last_span && U[span + 1] < b) ? U[span + 1] : b;
    total = total + piece_polygon_length<Norm>(poly, span, lo, hi);
    lo = hi;
    if (span == last_span) break;
  }
  return total;
}

}  // namespace nurbs
