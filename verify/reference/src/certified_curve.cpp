#include "nurbs_verify/certified_curve.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "wide_interval.hpp"

namespace nurbs_verify {

CertifiedCurve::CertifiedCurve(int degree, const std::vector<double>& knots,
                               const std::vector<std::array<double, 3>>& points, const std::vector<double>& weights)
    : degree_(static_cast<std::size_t>(degree)), knots_(knots), points_(points), weights_(weights) {
  if (degree < 1 || degree_ > kCertifiedMaxDegree)
    throw std::invalid_argument("the certified tier evaluates degrees 1 to " + std::to_string(kCertifiedMaxDegree));
}

// Level r of de Boor's triangle (P&T eq. 3.11) at u, of degree q on the window d (its q + 1 points,
// the first of index s - q) of a net whose knot j is knots_[j + offset], in span s of that knot
// vector. All levels at one u: de Boor's evaluation; at different ones: a blossom (P&T eq. 5.13).
template <class I>
void CertifiedCurve::triangle_level(Window<I>& d, std::size_t q, std::size_t offset, std::size_t s, std::size_t r,
                                    const I& u) const {
  const auto K = [&](std::size_t j) { return I(knots_[j + offset]); };
  bool at_a_point = true;
  if constexpr (!std::is_same_v<I, double>) at_a_point = u.lower() == u.upper();
  for (std::size_t j = q; j >= r; --j) {
    const std::size_t i = j + s - q;
    const I alpha = (u - K(i)) / (K(i + q - r + 1) - K(i));
    if (at_a_point) {                 // the convex form: d[j - 1]'s rounding enters once, weighed by 1 - alpha
      const I beta = I(1.0) - alpha;  // (CertifiedChord.RationalLinesAndStraightRunsDecide)
      for (int c = 0; c < 4; ++c) d[j][c] = beta * d[j - 1][c] + alpha * d[j][c];
    } else {  // over an interval of u the difference form is exact in alpha
      for (int c = 0; c < 4; ++c) d[j][c] = d[j - 1][c] + alpha * (d[j][c] - d[j - 1][c]);
    }
  }
}

// The piece [lo, hi]'s Bezier points, homogeneous: point i is the blossom at (lo x (p - i),
// hi x i). The triangle's first r levels at lo are shared: after each, the rest of the levels at
// hi give point p - r.
template <class I>
CertifiedCurve::Window<I> CertifiedCurve::bezier_points(const Window<I>& net, std::size_t s, double lo,
                                                        double hi) const {
  const std::size_t p = degree_;
  const I a(lo), b(hi);
  // Level t's alphas at hi, used by every r below it: computed once (triangle_level's convex form).
  std::array<std::array<I, kCertifiedMaxDegree + 1>, kCertifiedMaxDegree + 1> alpha_hi;
  for (std::size_t t = 1; t <= p; ++t)
    for (std::size_t j = t; j <= p; ++j) {
      const std::size_t i = j + s - p;
      alpha_hi[t][j] = (b - I(knots_[i])) / (I(knots_[i + p - t + 1]) - I(knots_[i]));
    }
  Window<I> at_lo = net, bezier;
  for (std::size_t r = 0; r <= p; ++r) {
    if (r > 0) triangle_level(at_lo, p, 0, s, r, a);
    Window<I> rest = at_lo;
    for (std::size_t t = r + 1; t <= p; ++t)
      for (std::size_t j = p; j >= t; --j) {
        const I alpha = alpha_hi[t][j], beta = I(1.0) - alpha;
        for (int c = 0; c < 4; ++c) rest[j][c] = beta * rest[j - 1][c] + alpha * rest[j][c];
      }
    bezier[p - r] = rest[p];
  }
  return bezier;
}

template <class I>
CertifiedCurve::Homogeneous<I> CertifiedCurve::de_boor(Window<I> d, std::size_t q, std::size_t offset, std::size_t s,
                                                       const I& u) const {
  for (std::size_t r = 1; r <= q; ++r) triangle_level(d, q, offset, s, r, u);
  return d[q];
}

template <class I>
CertifiedCurve::Window<I> CertifiedCurve::derivative_window(const Window<I>& previous, std::size_t size, std::size_t k,
                                                            std::size_t first) const {
  const I factor(static_cast<double>(degree_ - k + 1));
  Window<I> next;
  for (std::size_t j = 0; j + 1 < size; ++j) {
    const std::size_t i = first + j;
    Homogeneous<I> q{I(0.0), I(0.0), I(0.0), I(0.0)};
    if (knots_[i + degree_ + 1] != knots_[i + k]) {
      const I span = I(knots_[i + degree_ + 1]) - I(knots_[i + k]);
      for (int c = 0; c < 4; ++c) q[c] = factor * (previous[j + 1][c] - previous[j][c]) / span;
    }
    next[j] = q;
  }
  return next;
}

// The span's homogeneous points about the origin, w (P - O): their rounding is of the distance
// to a nearby point, not of the coordinates' size.
template <class I>
CertifiedCurve::Window<I> CertifiedCurve::span_net(std::size_t span, const std::array<double, 3>& origin) const {
  Window<I> net;  // fixed size: evaluating allocates nothing
  for (std::size_t i = span - degree_; i <= span; ++i) {
    const I w(weights_[i]);
    net[i + degree_ - span] = {w * (I(points_[i][0]) - I(origin[0])), w * (I(points_[i][1]) - I(origin[1])),
                               w * (I(points_[i][2]) - I(origin[2])), w};
  }
  return net;
}

template <class I>
CertifiedPointOf<I> CertifiedCurve::evaluate(std::size_t span, double lo, double hi,
                                             const std::array<double, 3>& origin) const {
  const I u(lo, hi);
  const std::size_t p = degree_, first = span - p;
  const Window<I> net = span_net<I>(span, origin);
  const Window<I> net1 = derivative_window(net, p + 1, 1, first);
  const Homogeneous<I> a = de_boor(net, p, 0, span, u);
  const Homogeneous<I> da = de_boor(net1, p - 1, 1, span - 1, u);
  const Homogeneous<I> d2a = p >= 2 ? de_boor(derivative_window(net1, p, 2, first), p - 2, 2, span - 2, u)
                                    : Homogeneous<I>{I(0.0), I(0.0), I(0.0), I(0.0)};
  CertifiedPointOf<I> out;
  out.c = {a[0] / a[3], a[1] / a[3], a[2] / a[3]};
  // The quotient rule of C = A / w: C' = (A' - w' C) / w, C'' = (A'' - 2 w' C' - w'' C) / w.
  out.d1 = {(da[0] - da[3] * out.c.x) / a[3], (da[1] - da[3] * out.c.y) / a[3], (da[2] - da[3] * out.c.z) / a[3]};
  const I two(2.0);
  out.d2 = {(d2a[0] - two * da[3] * out.d1.x - d2a[3] * out.c.x) / a[3],
            (d2a[1] - two * da[3] * out.d1.y - d2a[3] * out.c.y) / a[3],
            (d2a[2] - two * da[3] * out.d1.z - d2a[3] * out.c.z) / a[3]};
  return out;
}

template <class I>
SeriesVec3Of<I> CertifiedCurve::series(std::size_t span, double lo, double hi, const std::array<double, 3>& origin,
                                       std::size_t terms) const {
  const I u(lo, hi);
  const std::size_t p = degree_, first = span - p;
  std::array<SeriesOf<I>, 4> homogeneous{zero_series<I>(), zero_series<I>(), zero_series<I>(), zero_series<I>()};
  Window<I> net = span_net<I>(span, origin);
  if (lo < hi) {
    // Over a box, from the piece's Bezier form (P&T eq. 5.13: blossoms at lo and hi): A^(k) / k!
    // = binom(p, k) / h^k sum_i (Delta^k b_i) B_i^(p-k)(t) lies in the hull of its coefficients
    // (Bernstein polynomials are >= 0 and sum to 1). De Boor on an interval of u re-uses u at
    // every level: near a heavy weight that overestimate held 0 in w (issue #36's weight 1e14).
    Window<I> bezier = bezier_points<I>(net, span, lo, hi);
    const I h = I(hi) - I(lo);
    I scale(1.0);  // binom(p, k) / h^k
    for (std::size_t k = 0; k < terms && k <= p; ++k) {
      if (k > 0) {
        for (std::size_t i = 0; i + k <= p; ++i)
          for (int c = 0; c < 4; ++c) bezier[i][c] = bezier[i + 1][c] - bezier[i][c];
        scale = scale * I(static_cast<double>(p - k + 1)) / (I(static_cast<double>(k)) * h);
      }
      for (int c = 0; c < 4; ++c) {
        I range = bezier[0][c];
        for (std::size_t i = 1; i + k <= p; ++i) range = hull(range, bezier[i][c]);
        homogeneous[c][k] = range * scale;
      }
    }
  } else {
    I factorial(1.0);
    for (std::size_t k = 0; k < terms && k <= p; ++k) {  // a polynomial of degree p: nothing beyond
      if (k > 0) {
        net = derivative_window(net, p + 2 - k, k, first);
        factorial *= I(static_cast<double>(k));
      }
      const Homogeneous<I> d = de_boor(net, p - k, k, span - k, u);
      for (int c = 0; c < 4; ++c) homogeneous[c][k] = d[c] / factorial;
    }
  }
  const std::size_t weight_terms = p + 1;  // w is a polynomial of degree p in the span
  return {quotient(homogeneous[0], homogeneous[3], terms, weight_terms),
          quotient(homogeneous[1], homogeneous[3], terms, weight_terms),
          quotient(homogeneous[2], homogeneous[3], terms, weight_terms)};
}

template <class I>
std::array<Vec3Of<I>, 2> CertifiedCurve::piece_box(std::size_t span, double lo, double hi,
                                                   const std::array<double, 3>& origin) const {
  const Window<I> bezier = bezier_points<I>(span_net<I>(span, origin), span, lo, hi);
  std::array<I, 3> min, max;
  for (std::size_t i = 0; i <= degree_; ++i) {
    const Homogeneous<I>& d = bezier[i];
    for (int c = 0; c < 3; ++c) {
      const I x = d[c] / d[3];
      min[c] = i == 0 ? x : I(std::min(min[c].lower(), x.lower()));
      max[c] = i == 0 ? x : I(std::max(max[c].upper(), x.upper()));
    }
  }
  return {Vec3Of<I>{I(min[0].lower()), I(min[1].lower()), I(min[2].lower())},
          Vec3Of<I>{I(max[0].upper()), I(max[1].upper()), I(max[2].upper())}};
}

template <class I>
std::array<Vec3Of<I>, kCertifiedMaxDegree + 1> CertifiedCurve::bezier_hull(std::size_t span, double lo, double hi,
                                                                           const std::array<double, 3>& origin) const {
  const Window<I> bezier = bezier_points<I>(span_net<I>(span, origin), span, lo, hi);
  std::array<Vec3Of<I>, kCertifiedMaxDegree + 1> out;
  for (std::size_t i = 0; i <= degree_; ++i) {
    const Homogeneous<I>& d = bezier[i];
    out[i] = {d[0] / d[3], d[1] / d[3], d[2] / d[3]};
  }
  return out;
}

std::array<double, 3> CertifiedCurve::point_near(double u) const {
  const std::size_t s = span_of(u);
  const std::array<double, 3>& first = points_[s - degree_];
  // Any nearby double will do: de Boor's triangle in plain doubles.
  const Homogeneous<double> a = de_boor(span_net<double>(s, first), degree_, 0, s, u);
  const std::array<double, 3> near{first[0] + a[0] / a[3], first[1] + a[1] / a[3], first[2] + a[2] / a[3]};
  return std::isfinite(near[0]) && std::isfinite(near[1]) && std::isfinite(near[2]) ? near : first;
}

std::size_t CertifiedCurve::span_of(double u) const {
  const std::size_t last = knots_.size() - degree_ - 2;  // the highest span index, n
  const auto first = knots_.begin() + static_cast<std::ptrdiff_t>(degree_);
  std::size_t s =
      static_cast<std::size_t>(std::upper_bound(first, knots_.begin() + static_cast<std::ptrdiff_t>(last + 1), u) -
                               knots_.begin()) -
      1;
  s = std::clamp(s, degree_, last);
  while (s > degree_ && knots_[s] == knots_[s + 1]) --s;  // u_end: the last span that is not empty
  return s;
}

std::vector<double> CertifiedCurve::breakpoints_inside(double a, double b) const {
  std::vector<double> out;
  // By binary search: a step's work is not the curve's knot count, thousands on a planar arc of
  // many turns (CertifiedCurve.BreakpointsInsideAStepAreFoundAmongManyKnots).
  const auto first = knots_.begin() + static_cast<std::ptrdiff_t>(degree_ + 1);
  const auto last = knots_.end() - static_cast<std::ptrdiff_t>(degree_ + 1);
  for (auto it = std::upper_bound(first, last, a); it != last && *it < b; ++it)
    if (out.empty() || out.back() != *it) out.push_back(*it);
  return out;
}

// The two arithmetics the tier runs in (IntervalPrecision).
#define NURBS_VERIFY_INSTANTIATE(I)                                                                                   \
  template CertifiedPointOf<I> CertifiedCurve::evaluate<I>(std::size_t, double, double, const std::array<double, 3>&) \
      const;                                                                                                          \
  template SeriesVec3Of<I> CertifiedCurve::series<I>(std::size_t, double, double, const std::array<double, 3>&,       \
                                                     std::size_t) const;                                              \
  template std::array<Vec3Of<I>, 2> CertifiedCurve::piece_box<I>(std::size_t, double, double,                         \
                                                                 const std::array<double, 3>&) const;                 \
  template std::array<Vec3Of<I>, kCertifiedMaxDegree + 1> CertifiedCurve::bezier_hull<I>(                             \
      std::size_t, double, double, const std::array<double, 3>&) const;
NURBS_VERIFY_INSTANTIATE(Interval)
NURBS_VERIFY_INSTANTIATE(WideInterval)
#undef NURBS_VERIFY_INSTANTIATE

}  // namespace nurbs_verify
