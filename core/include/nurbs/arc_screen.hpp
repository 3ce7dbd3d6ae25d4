#pragma once
// The screen in front of the arc bound (arc_bound.hpp): a proof, in a few instructions, that a
// step's arc is within its limit, so that the control polygon is built only where it is not.
//
// Proof. Let M2 >= |C''| on [u_k, u_k + h] (C' continuous there). For u in that interval
//   |C'(u)| <= |C'(u_k)| + |C'(u) - C'(u_k)| <= |C'(u_k)| + M2 (u - u_k),
// and integrating,
//   arc(u_k, u_k + h) = int |C'(u)| du <= |C'(u_k)| h + M2 h^2 / 2.
// |C'(u_k)| is the speed the period's update already has (eq. 10); the step pays for two
// multiplies, an add and a compare. Where |C'| varies by orders within a span a first-order
// bound (max |C'|) h trips on every period; this one trips only where M2 h^2 / 2 nears V T.
//
// M2 once per span, before motion, from the curve's own control points (not the period's power
// basis, whose coefficients cancel on tiny or heavily weighted spans). On span [U_s, U_{s+1}] of
// width h_s the homogeneous curve is a Bezier piece of degree p in s = (u - U_s) / h_s; its
// points are the blossoms Pw(U_s^(p-i), U_{s+1}^i), by de Boor's recurrence with one argument
// per level (corner cutting, P&T sec. 5.2), convex combinations. With (X, w) that piece and
// primes in s (P&T eq. 4.8 differentiated once more):
//   C' = N / (h_s w^2),        N = X' w - X w',
//   C'' = R / (h_s^2 w^3),     R = N' w - 2 N w',
// all in Bernstein form (a derivative's coefficients are p (b_{i+1} - b_i), a product's the
// binomially weighted sums of theirs). R has degree 3p - 2; R(s) is a convex combination of
// its coefficients beta_i, and w of its omega_i (positive for positive weights), so
//   |C''| <= max_i |beta_i| / (h_s^2 (min_i omega_i)^3) = M2.
// Rounding: the same operations on the absolute values of every term (subtractions as sums)
// give each coefficient's magnitude; a computed coefficient is within gamma x its magnitude of
// the exact one (Higham, Accuracy and Stability, sec. 3.1), and M2 takes that error against
// itself. The period's |C'(u_k)| comes from its span polynomials; the screen's sum
// h (|C'| + h M2 / 2) is exact to their few ulps, which kMaxPeriodArcFactor's margin under
// nurbs-verify's limit of 3 V T absorbs.
//
// Across a knot of multiplicity 1 on a curve of degree >= 2, C' is continuous and M2 is the
// larger of the two spans'; any other crossing, or a span whose w has no positive bound, says
// nothing and the polygon decides. The batched SIMD kernel (core/src/batched_kernel.cc)
// repeats the screen's operation order. Test: ArcScreen.HoldsAboveEverySpansSecondDerivative.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "nurbs/arc_bound.hpp"
#include "nurbs/inline.hpp"
#include "nurbs/limits.hpp"
#include "nurbs/nurbs_curve.hpp"

namespace nurbs {

template <class Scalar>
class ArcScreen {
 public:
  /// M2 / 2 of every span of `curve` (the only allocation; done once).
  explicit ArcScreen(const NurbsCurve<Scalar>& curve)
      : first_span_(static_cast<std::size_t>(curve.degree())), smooth_joins_(curve.degree() >= 2) {
    const auto& U = curve.knots();
    half_bound_.assign(curve.n() + 1 - first_span_, Scalar(0));
    for (std::size_t s = first_span_; s <= curve.n(); ++s)
      if (U[s] < U[s + 1]) half_bound_[s - first_span_] = second_derivative_bound(curve, s) * Scalar(0.5);
  }

  /// M2 / 2 of span `span`, mm/u^2 (infinite where the span has no bound).
  const Scalar& half_bound(std::size_t span) const noexcept { return half_bound_[span - first_span_]; }

  /// True if the arc of the step of h from u_k (speed |C'(u_k)|, in span `from`) to a u in span
  /// `to` is provably at most `longest` (mm); false says nothing. NaN gives false.
  NURBS_ALWAYS_INLINE bool within(std::size_t from, std::size_t to, const Scalar& speed, const Scalar& h,
                                  const Scalar& longest) const noexcept {
    Scalar m = half_bound(from);
    if (to != from) {
      if (to != from + 1 || !smooth_joins_) return false;
      using std::max;
      m = max(m, half_bound(to));
    }
    return h * (speed + h * m) <= longest;
  }

  template <class F>
  void for_each_buffer(F&& f) const {
    f(static_cast<const void*>(half_bound_.data()), half_bound_.size() * sizeof(Scalar));
  }

  /// M2 >= max |C''| over span s (mm/u^2): the header's bound, with its rounding.
  static Scalar second_derivative_bound(const NurbsCurve<Scalar>& curve, std::size_t s) {
    using std::abs;
    using std::max;
    using std::sqrt;
    const int p = curve.degree();
    const Scalar eps = std::numeric_limits<Scalar>::epsilon();
    const Bernstein value = numerator_bernstein<false>(curve, s);
    const Bernstein size = numerator_bernstein<true>(curve, s);
    // Operations on one coefficient's path, more than any: gamma = k eps / (1 - k eps).
    const Scalar k = Scalar(32 * p + 64);
    const Scalar gamma = k * eps / (Scalar(1) - k * eps);
    Scalar r_max(0);
    for (int i = 0; i <= 3 * p - 2; ++i) {
      Scalar sum(0);
      for (int m = 0; m < 3; ++m) {
        const Scalar c = abs(value.r[i][m]) + gamma * size.r[i][m];
        sum += c * c;
      }
      r_max = max(r_max, sqrt(sum));
    }
    Scalar w_min = std::numeric_limits<Scalar>::infinity();
    for (int i = 0; i <= p; ++i) w_min = std::min(w_min, value.w[i] - gamma * size.w[i]);
    if (!(w_min > Scalar(0))) return std::numeric_limits<Scalar>::infinity();
    const auto& U = curve.knots();
    const Scalar h = U[s + 1] - U[s];
    return r_max / (h * h * w_min * w_min * w_min) * (Scalar(1) + Scalar(16) * eps);  // and h's rounding
  }

 private:
  static constexpr int kTerms = 3 * kMaxDegree - 1;  // R: degree 3p - 2
  using Row = std::array<Scalar, 4>;                 // (X, w) or (x, y, z, -)
  struct Bernstein {
    std::array<Row, kTerms> r{};             // R's coefficients (x, y, z)
    std::array<Scalar, kMaxDegree + 1> w{};  // w's coefficients
  };

  /// Adds factor x f g to out in Bernstein form, f of degree m (its x, y, z), g of degree n:
  /// C(m, i) C(n, j) / C(m + n, i + j) f_i g_j at i + j.
  template <std::size_t F, std::size_t G, std::size_t O>
  static void add_product(const std::array<Row, F>& f, int m, const std::array<Scalar, G>& g, int n,
                          const Scalar& factor, std::array<Row, O>& out) {
    for (int i = 0; i <= m; ++i)
      for (int j = 0; j <= n; ++j) {
        // The binomials are exact; their ratio rounds once (within gamma).
        const Scalar ratio =
            Scalar(detail::binomial(m, i)) * Scalar(detail::binomial(n, j)) / Scalar(detail::binomial(m + n, i + j));
        const Scalar c = ratio * factor * g[j];
        for (int q = 0; q < 3; ++q) out[i + j][q] = out[i + j][q] + c * f[i][q];
      }
  }

  /// R and w of span s in Bernstein form on [U_s, U_{s+1}]. Magnitude: the same operations on
  /// the terms' absolute values, subtractions as sums (the error budget of each coefficient).
  template <bool Magnitude>
  static Bernstein numerator_bernstein(const NurbsCurve<Scalar>& curve, std::size_t s) {
    using std::abs;
    auto in = [](const Scalar& x) { return Magnitude ? Scalar(abs(x)) : x; };
    const Scalar sign = Magnitude ? Scalar(1) : Scalar(-1);  // what a subtraction adds
    const int p = curve.degree();
    const auto& U = curve.knots();
    const auto& Pw = curve.weighted_points();
    // The piece's points: blossoms by de Boor's recurrence, argument U_s at the first p - i
    // levels and U_{s+1} at the rest (the weights alpha lie in [0, 1]).
    std::array<Row, kMaxDegree + 1> B{};
    for (int i = 0; i <= p; ++i) {
      std::array<Row, kMaxDegree + 1> d;
      for (int j = 0; j <= p; ++j) {
        const auto& q = Pw[s - static_cast<std::size_t>(p) + static_cast<std::size_t>(j)];
        d[j] = {in(q.wp.x), in(q.wp.y), in(q.wp.z), in(q.w)};
      }
      for (int r = 1; r <= p; ++r) {
        const Scalar& t = r <= p - i ? U[s] : U[s + 1];
        for (int j = p; j >= r; --j) {
          const std::size_t at = s - static_cast<std::size_t>(p) + static_cast<std::size_t>(j);
          const Scalar alpha = (t - U[at]) / (U[at + static_cast<std::size_t>(p + 1 - r)] - U[at]);
          for (int m = 0; m < 4; ++m) d[j][m] = (Scalar(1) - alpha) * d[j - 1][m] + alpha * d[j][m];
        }
      }
      B[i] = d[p];
    }
    // X' and w' on [0, 1]: p (B_{i+1} - B_i).
    std::array<Row, kMaxDegree + 1> D{};
    std::array<Scalar, kMaxDegree + 1> w{}, dw{};
    for (int i = 0; i <= p; ++i) w[i] = B[i][3];
    for (int i = 0; i < p; ++i)
      for (int m = 0; m < 4; ++m) D[i][m] = Scalar(p) * (B[i + 1][m] + sign * B[i][m]);
    for (int i = 0; i < p; ++i) dw[i] = D[i][3];
    // N = X' w - X w' (degree 2p - 1), N' (degree 2p - 2), R = N' w - 2 N w' (degree 3p - 2).
    std::array<Row, 2 * kMaxDegree> N{}, dN{};
    add_product(D, p - 1, w, p, Scalar(1), N);
    add_product(B, p, dw, p - 1, sign, N);
    const int n = 2 * p - 1;
    for (int i = 0; i < n; ++i)
      for (int m = 0; m < 3; ++m) dN[i][m] = Scalar(n) * (N[i + 1][m] + sign * N[i][m]);
    Bernstein out;
    add_product(dN, n - 1, w, p, Scalar(1), out.r);
    add_product(N, n, dw, p - 1, Scalar(2) * sign, out.r);
    out.w = w;
    return out;
  }

  std::size_t first_span_;
  bool smooth_joins_;
  std::vector<Scalar> half_bound_;  // (span - p): M2 / 2, mm/u^2
};

}  // namespace nurbs
