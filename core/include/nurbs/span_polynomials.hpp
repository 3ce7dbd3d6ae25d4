#pragma once
// The curve as piecewise polynomials, converted once before motion so that the period
// step evaluates a polynomial instead of rebuilding basis functions.
//
// On span [u_s, u_{s+1}) the homogeneous curve Cw(u) = sum_j N_{j,p}(u) Pw_j (P&T eq. 4.2)
// is a polynomial of degree p. In the local parameter t = u - m, m the span's midpoint, it is
//   Cw(u) = sum_k a_k t^k,  a_k = Cw^(k)(m) / k!        (Taylor at the midpoint)
// with the A^(k)(m), w^(k)(m) taken from P&T A2.3. Centring halves |t| against an
// expansion at the span start, which keeps the power basis within a few ulps up to p = 5.
// Evaluation is then Estrin's scheme (estrin.hpp) on the coefficients of the polynomial and
// of its first and second derivative, for the four homogeneous components, and the
// quotient rule of P&T eq. 4.8. The degree is a template parameter for p = 1..5 (the loops
// unroll; the common CNC degrees), a runtime loop above.

#include <array>
#include <cstddef>
#include <vector>

#include "nurbs/basis_functions.hpp"
#include "nurbs/estrin.hpp"
#include "nurbs/evaluate.hpp"
#include "nurbs/local_geometry.hpp"
#include "nurbs/nurbs_curve.hpp"

namespace nurbs {

/// C, C', C'' at one u and the local geometry the next period's update reads.
template <class Scalar>
struct SpanPoint {
  Derivatives<2, Scalar> d;
  LocalGeometry<Scalar> g;
};

template <class Scalar>
class SpanPolynomials {
 public:
  /// Coefficients of every span (the only allocation; done once).
  explicit SpanPolynomials(const NurbsCurve<Scalar>& curve)
      : degree_(curve.degree()), first_span_(static_cast<std::size_t>(curve.degree())) {
    const auto& U = curve.knots();
    const auto& Pw = curve.weighted_points();
    const std::size_t p = first_span_;
    const std::size_t spans = curve.n() - p + 1;
    const std::size_t stride = p + 1;
    for (const Scalar& w : curve.weights()) rational_ = rational_ || w != Scalar(1);
    coefficients_.assign(spans * stride, Homogeneous{});
    origins_.assign(spans, Scalar(0));
    for (std::size_t s = p; s <= curve.n(); ++s) {
      const std::size_t slot = s - p;
      if (!(U[s] < U[s + 1])) continue;  // empty span (repeated knot): never evaluated
      const Scalar mid = (U[s] + U[s + 1]) / Scalar(2);
      origins_[slot] = mid;
      BasisDerivatives<kMaxDegree, Scalar> N;
      basis_derivatives<kMaxDegree>(U, degree_, s, mid, N);  // all orders up to p
      Scalar factorial(1);
      for (std::size_t k = 0; k <= p; ++k) {
        if (k > 1) factorial *= Scalar(static_cast<int>(k));
        Homogeneous a{};
        for (std::size_t j = 0; j <= p; ++j) {
          const auto& q = Pw[s - p + j];
          const Scalar b = N[k][j] / factorial;
          a[0] += q.wp.x * b;
          a[1] += q.wp.y * b;
          a[2] += q.wp.z * b;
          a[3] += q.w * b;
        }
        coefficients_[slot * stride + k] = a;
      }
      // A stationary span is the constant C = P, stored exactly: a heavy weight's Taylor
      // coefficients would cancel to a position off the point near the span's small-weight end
      // (StressRegression.AStationarySpanBesideAHeavyWeightIsItsPointExactly).
      if (is_stationary_span(curve, s)) {
        const auto& P = curve.control_points()[s - p];
        coefficients_[slot * stride] = {P.x, P.y, P.z, Scalar(1)};
        for (std::size_t k = 1; k <= p; ++k) coefficients_[slot * stride + k] = Homogeneous{};
      }
    }
  }

  /// Calls f(pointer, bytes) for each heap buffer (for cache-state benchmarks).
  template <class F>
  void for_each_buffer(F&& f) const {
    f(static_cast<const void*>(coefficients_.data()), coefficients_.size() * sizeof(Homogeneous));
    f(static_cast<const void*>(origins_.data()), origins_.size() * sizeof(Scalar));
  }

  /// Taylor coefficient a_k of span `span` as (w x, w y, w z, w), and the span's origin
  /// (midpoint): what the batched interpolator gathers into its SIMD lanes.
  const std::array<Scalar, 4>& coefficient(std::size_t span, int k) const noexcept {
    return coefficients_[(span - first_span_) * (first_span_ + 1) + static_cast<std::size_t>(k)];
  }
  const Scalar& origin(std::size_t span) const noexcept { return origins_[span - first_span_]; }

  /// C, C', C'' at u in knot span `span` (from find_span), mm, mm/u, mm/u^2.
  Derivatives<2, Scalar> derivatives(const Scalar& u, std::size_t span) const noexcept {
    SpanPoint<Scalar> out;
    if (rational_)
      by_degree<true, false>(u, span, out);
    else
      by_degree<false, false>(u, span, out);
    return out.d;
  }

  /// The same C, C', C'' and their local geometry, computed from the homogeneous
  /// derivatives on a rational curve (local_geometry_homogeneous: the next u does not wait
  /// for 1/w), written in place. What the period step calls.
  void point(const Scalar& u, std::size_t span, SpanPoint<Scalar>& out) const noexcept {
    if (rational_)
      by_degree<true, true>(u, span, out);
    else
      by_degree<false, true>(u, span, out);
  }

  /// |C'(u)| alone, mm/u, for quadrature: the same operations as derivatives() for C',
  /// without C'' (so the same value, bit for bit, at about half the cost).
  Scalar speed(const Scalar& u, std::size_t span) const noexcept {
    switch (degree_) {
      case 1: return speed_of<1>(u, span);
      case 2: return speed_of<2>(u, span);
      case 3: return speed_of<3>(u, span);
      case 4: return speed_of<4>(u, span);
      case 5: return speed_of<5>(u, span);
      default: return speed_of<0>(u, span);
    }
  }

  /// True unless every weight is 1 (then w = 1 and the quotient rule is skipped).
  bool rational() const noexcept { return rational_; }
  int degree() const noexcept { return degree_; }

 private:
  template <bool Rational, bool Geometry>
  void by_degree(const Scalar& u, std::size_t span, SpanPoint<Scalar>& out) const noexcept {
    switch (degree_) {
      case 1: return evaluate<1, Rational, Geometry>(u, span, out);
      case 2: return evaluate<2, Rational, Geometry>(u, span, out);
      case 3: return evaluate<3, Rational, Geometry>(u, span, out);
      case 4: return evaluate<4, Rational, Geometry>(u, span, out);
      case 5: return evaluate<5, Rational, Geometry>(u, span, out);
      default: return evaluate<0, Rational, Geometry>(u, span, out);  // 0: the runtime-degree loop
    }
  }

  using Homogeneous = std::array<Scalar, 4>;  // (w x, w y, w z, w) coefficient
  using Terms = std::array<Scalar, (kMaxDegree + 1)>;

  /// The Order-th derivative's polynomial (p + 1 - Order terms) by Estrin: straight-line
  /// code for a compile-time degree P, the loop for the runtime degree (P = 0).
  template <int P, int Order>
  NURBS_ALWAYS_INLINE Scalar polynomial(Terms& c, const Scalar& t) const noexcept {
    if constexpr (P > 0)
      return estrin<P + 1 - Order>(c, t);
    else
      return estrin(c, degree_ + 1 - Order, t);
  }

  /// Component c of the span's Taylor coefficients a_k (the polynomial) and of those of its
  /// first derivative, (k + 1) a_{k+1}.
  template <int P>
  void load_terms(const Homogeneous* a, int c, Terms& c0, Terms& c1) const noexcept {
    const int p = P > 0 ? P : degree_;
    for (int k = 0; k <= p; ++k) c0[k] = a[k][c];
    for (int k = 0; k < p; ++k) c1[k] = a[k + 1][c] * Scalar(k + 1);
  }
  /// ... and of its second derivative, (k + 1)(k + 2) a_{k+2}.
  template <int P>
  void load_second_terms(const Homogeneous* a, int c, Terms& c2) const noexcept {
    const int p = P > 0 ? P : degree_;
    for (int k = 0; k + 1 < p; ++k) c2[k] = a[k + 2][c] * Scalar((k + 1) * (k + 2));
  }

  /// Value and first derivative as in evaluate(), then |C'| (P = 0: runtime degree).
  template <int P>
  Scalar speed_of(const Scalar& u, std::size_t span) const noexcept {
    using std::sqrt;
    const int p = P > 0 ? P : degree_;
    const std::size_t stride = static_cast<std::size_t>(p) + 1;
    const Homogeneous* a = &coefficients_[(span - first_span_) * stride];
    const Scalar t = u - origins_[span - first_span_];
    std::array<Scalar, 4> v, d1;
    for (int c = 0; c < 4; ++c) {
      Terms c0, c1;
      load_terms<P>(a, c, c0, c1);
      v[c] = polynomial<P, 0>(c0, t);
      d1[c] = polynomial<P, 1>(c1, t);
    }
    Vec3<Scalar> c1(d1[0], d1[1], d1[2]);
    if (rational_) {
      const Scalar w = v[3], w1 = d1[3];
      const Scalar r = Scalar(1) / w;
      const Scalar r2 = r * r;
      c1 = Vec3<Scalar>((w * d1[0] - w1 * v[0]) * r2, (w * d1[1] - w1 * v[1]) * r2, (w * d1[2] - w1 * v[2]) * r2);
    }
    return sqrt(dot(c1, c1));
  }

  /// Value, first and second derivative by Estrin (P = 0: runtime degree); with Geometry,
  /// also the local geometry of the result.
  template <int P, bool Rational, bool Geometry>
  void evaluate(const Scalar& u, std::size_t span, SpanPoint<Scalar>& out) const noexcept {
    const int p = P > 0 ? P : degree_;
    const std::size_t stride = static_cast<std::size_t>(p) + 1;
    const Homogeneous* a = &coefficients_[(span - first_span_) * stride];
    const Scalar t = u - origins_[span - first_span_];
    std::array<Scalar, 4> v, d1, d2;
    for (int c = 0; c < 4; ++c) {
      Terms c0, c1, c2;
      if constexpr (P == 0) c2.fill(Scalar(0));  // the loop's reads, unlike the tree's, are opaque to GCC's warnings
      load_terms<P>(a, c, c0, c1);
      load_second_terms<P>(a, c, c2);
      v[c] = polynomial<P, 0>(c0, t);
      d1[c] = polynomial<P, 1>(c1, t);
      d2[c] = polynomial<P, 2>(c2, t);
    }
    Derivatives<2, Scalar>& C = out.d;
    if constexpr (!Rational) {  // w = 1: the homogeneous curve is the curve
      C = {Vec3<Scalar>(v[0], v[1], v[2]), Vec3<Scalar>(d1[0], d1[1], d1[2]), Vec3<Scalar>(d2[0], d2[1], d2[2])};
      if constexpr (Geometry) out.g = local_geometry(C);
      return;
    }
    // Quotient rule, P&T eq. 4.8, arranged so that the reciprocal r = 1/w is not on the
    // path to C' (the path the next period's u waits for): with N1 = w A' - w' A,
    // C' = N1 r^2, and with N2 = w A'' - 2 w' C' - w'' C... written on N1,
    // C'' = (w^2 A'' - 2 w' N1 - w w'' A) r^3. N1 and N2 need no division; r, r^2, r^3 are
    // computed beside them.
    const Scalar w = v[3], w1 = d1[3], w2 = d2[3];
    const Scalar r = Scalar(1) / w;
    const Scalar r2 = r * r;
    const Scalar r3 = r2 * r;
    const Scalar ww = w * w, ww2 = w * w2, w1x2 = Scalar(2) * w1;
    Scalar n1[3], n2[3];
    for (int c = 0; c < 3; ++c) n1[c] = w * d1[c] - w1 * v[c];
    for (int c = 0; c < 3; ++c) n2[c] = ww * d2[c] - w1x2 * n1[c] - ww2 * v[c];
    C[0] = Vec3<Scalar>(v[0] * r, v[1] * r, v[2] * r);
    C[1] = Vec3<Scalar>(n1[0] * r2, n1[1] * r2, n1[2] * r2);
    C[2] = Vec3<Scalar>(n2[0] * r3, n2[1] * r3, n2[2] * r3);
    if constexpr (Geometry) {
      out.g = local_geometry_homogeneous(w, r, Vec3<Scalar>(n1[0], n1[1], n1[2]), Vec3<Scalar>(n2[0], n2[1], n2[2]));
    }
  }

  int degree_;
  bool rational_ = false;
  std::size_t first_span_;
  std::vector<Homogeneous> coefficients_;  // (span - p) * (p + 1) + k
  std::vector<Scalar> origins_;            // midpoint of each span
};

}  // namespace nurbs
