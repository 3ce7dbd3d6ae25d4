#include "nurbs_verify/certified_curve.hpp"

#include <algorithm>

namespace nurbs_verify {

CertifiedCurve::CertifiedCurve(int degree, const std::vector<double>& knots,
                               const std::vector<std::array<double, 3>>& points, const std::vector<double>& weights)
    : degree_(static_cast<std::size_t>(degree)), knots_(knots) {
  const IntervalRounding upward;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Interval w(weights[i]);
    net_.push_back({Interval(points[i][0]) * w, Interval(points[i][1]) * w, Interval(points[i][2]) * w, w});
  }
  // The derivative net of the homogeneous B-spline (P&T eq. 3.8, A3.3):
  //   Q_i = p (P_{i+1} - P_i) / (u_{i+p+1} - u_{i+1}); a zero denominator (a repeated knot's
  //   coincident points) contributes nothing.
  const Interval p(static_cast<double>(degree_));
  for (std::size_t i = 0; i + 1 < net_.size(); ++i) {
    Homogeneous q{Interval(0.0), Interval(0.0), Interval(0.0), Interval(0.0)};
    if (knots_[i + degree_ + 1] != knots_[i + 1]) {
      const Interval span = Interval(knots_[i + degree_ + 1]) - Interval(knots_[i + 1]);
      for (int c = 0; c < 4; ++c) q[c] = p * (net_[i + 1][c] - net_[i][c]) / span;
    }
    derivative_net_.push_back(q);
  }
}

// de Boor's triangle (P&T eq. 3.11) of degree q on `net` whose knot j is knots_[j + offset],
// in the span s of that knot vector; every alpha and combination an interval.
CertifiedCurve::Homogeneous CertifiedCurve::de_boor(const std::vector<Homogeneous>& net, std::size_t q,
                                                    std::size_t offset, std::size_t s, const Interval& u) const {
  std::vector<Homogeneous> d(net.begin() + static_cast<std::ptrdiff_t>(s - q),
                             net.begin() + static_cast<std::ptrdiff_t>(s + 1));
  const auto K = [&](std::size_t j) { return Interval(knots_[j + offset]); };
  for (std::size_t r = 1; r <= q; ++r)
    for (std::size_t j = q; j >= r; --j) {
      const std::size_t i = j + s - q;
      const Interval alpha = (u - K(i)) / (K(i + q - r + 1) - K(i));
      for (int c = 0; c < 4; ++c) d[j][c] = d[j - 1][c] + alpha * (d[j][c] - d[j - 1][c]);
    }
  return d[q];
}

CertifiedPoint CertifiedCurve::evaluate(std::size_t span, double lo, double hi) const {
  const Interval u(lo, hi);
  const Homogeneous a = de_boor(net_, degree_, 0, span, u);
  const Homogeneous da = de_boor(derivative_net_, degree_ - 1, 1, span - 1, u);
  CertifiedPoint out;
  out.c = {a[0] / a[3], a[1] / a[3], a[2] / a[3]};
  // The quotient rule of C = A / w: C' = (A' - w' C) / w.
  out.d1 = {(da[0] - da[3] * out.c.x) / a[3], (da[1] - da[3] * out.c.y) / a[3], (da[2] - da[3] * out.c.z) / a[3]};
  return out;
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
  for (std::size_t i = degree_ + 1; i + degree_ + 1 < knots_.size(); ++i)
    if (knots_[i] > a && knots_[i] < b && (out.empty() || out.back() != knots_[i])) out.push_back(knots_[i]);
  return out;
}

}  // namespace nurbs_verify
