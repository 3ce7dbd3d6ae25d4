#include "nurbs_verify/reference_curve.hpp"

#include <algorithm>

namespace nurbs_verify {
namespace {
RealVec3 project(const std::array<Real, 4>& h) { return {h[0] / h[3], h[1] / h[3], h[2] / h[3]}; }
}  // namespace

ReferenceCurve::ReferenceCurve(int degree, const std::vector<double>& knots,
                               const std::vector<std::array<double, 3>>& points, const std::vector<double>& weights)
    : degree_(static_cast<std::size_t>(degree)) {
  knots_.reserve(knots.size());
  for (double k : knots) knots_.emplace_back(k);  // doubles convert exactly
  std::vector<Homogeneous> net;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Real w(weights[i]);
    const auto& p = points[i];
    net.push_back({Real(p[0]) * w, Real(p[1]) * w, Real(p[2]) * w, w});  // exact products
  }
  nets_.push_back(net);
  // Derivative nets of the homogeneous B-spline (P&T eq. 3.8, A3.3):
  //   Q^(k)_i = (p-k+1) (Q^(k-1)_{i+1} - Q^(k-1)_i) / (u_{i+p+1} - u_{i+k}).
  // A zero denominator only pairs with coincident points of a repeated knot; the term
  // then does not contribute and is set to zero.
  for (std::size_t k = 1; k <= std::min<std::size_t>(2, degree_); ++k) {
    const auto& prev = nets_[k - 1];
    std::vector<Homogeneous> next;
    for (std::size_t i = 0; i + 1 < prev.size(); ++i) {
      const Real span = knots_[i + degree_ + 1] - knots_[i + k];
      Homogeneous q{};
      if (span != 0) {
        const Real f = Real(static_cast<int>(degree_ - k + 1)) / span;
        for (int c = 0; c < 4; ++c) q[c] = f * (prev[i + 1][c] - prev[i][c]);
      }
      next.push_back(q);
    }
    nets_.push_back(next);
  }
  for (std::size_t i = degree_; i + degree_ < knots_.size(); ++i) {
    if (breakpoints_.empty() || knots_[i] != breakpoints_.back()) {
      breakpoints_.push_back(knots_[i]);
      // The knots are sorted: a value's copies are one run (equal_range, not a count over all
      // knots, which made building the reference quadratic in the control points).
      const auto run = std::equal_range(knots_.begin(), knots_.end(), knots_[i]);
      multiplicity_.push_back(static_cast<int>(run.second - run.first));
    }
  }
}

ReferenceCurve::ReferenceCurve(int degree, const std::vector<double>& knots,
                               const std::vector<std::array<double, 3>>& points, const std::vector<double>& weights,
                               const HelixNumbers& helix)
    : ReferenceCurve(degree, knots, points, weights) {
  helix_.emplace(helix);
}

void ReferenceCurve::onto_helix(RealDerivatives& d, const Real& u, int order) const {
  if (helix_) helix_->at_angle_of(d, fraction_of(u), order);
}

Real ReferenceCurve::helix_length(const Real& a, const Real& b) const {
  const auto fit = [&](const Real& u) { return project(de_boor(0, span_of(u), u)); };
  return helix_->length(fit(a), fraction_of(a), fit(b), fraction_of(b));
}

std::size_t ReferenceCurve::span_of(const Real& u) const {
  const std::size_t n = nets_[0].size() - 1;
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), u);
  const auto s = static_cast<std::ptrdiff_t>(it - knots_.begin()) - 1;
  return std::clamp<std::size_t>(static_cast<std::size_t>(std::max<std::ptrdiff_t>(s, 0)), degree_, n);
}

ReferenceCurve::Homogeneous ReferenceCurve::de_boor(std::size_t k, std::size_t s, const Real& u) const {
  if (k > degree_) return Homogeneous{};
  const std::size_t q = degree_ - k;  // degree of the derivative curve
  // The k-th derivative lives on U with k knots dropped at each end: V[j] = U[j + k],
  // and span s of U is span s - k of V. Work in U's indices directly.
  const auto& net = nets_[k];
  std::array<Homogeneous, 12> d;
  for (std::size_t j = 0; j <= q; ++j) d[j] = net[j + s - degree_];
  for (std::size_t r = 1; r <= q; ++r) {
    for (std::size_t j = q; j >= r; --j) {
      // alpha = (u - V[j+s'-q]) / (V[j+1+s'-r] - V[j+s'-q]) with s' = s-k, V[i] = U[i+k].
      const Real& lo = knots_[j + s - q];
      const Real& hi = knots_[j + 1 + s - r];
      const Real alpha = (u - lo) / (hi - lo);
      for (int c = 0; c < 4; ++c) d[j][c] = (1 - alpha) * d[j - 1][c] + alpha * d[j][c];
    }
  }
  return d[q];
}

RealVec3 ReferenceCurve::point(const Real& u) const {
  RealDerivatives d;
  d.c = project(de_boor(0, span_of(u), u));
  onto_helix(d, u, 0);
  return d.c;
}

void ReferenceCurve::point_and_tangent(const Real& u, RealVec3& c, RealVec3& d1) const {
  const std::size_t s = span_of(u);
  const auto A = de_boor(0, s, u);
  const auto A1 = de_boor(1, s, u);
  RealDerivatives d;
  d.c = project(A);
  // C' = (A' - w' C) / w.
  d.d1 = {(A1[0] - A1[3] * d.c.x) / A[3], (A1[1] - A1[3] * d.c.y) / A[3], (A1[2] - A1[3] * d.c.z) / A[3]};
  onto_helix(d, u, 1);
  c = d.c;
  d1 = d.d1;
}

RealDerivatives ReferenceCurve::derivatives(const Real& u) const {
  const std::size_t s = span_of(u);
  const auto A = de_boor(0, s, u);
  const auto A1 = de_boor(1, s, u);
  const auto A2 = de_boor(2, s, u);
  RealDerivatives r;
  r.c = project(A);
  const Real* cx[3] = {&r.c.x, &r.c.y, &r.c.z};
  Real* d1[3] = {&r.d1.x, &r.d1.y, &r.d1.z};
  Real* d2[3] = {&r.d2.x, &r.d2.y, &r.d2.z};
  for (int i = 0; i < 3; ++i) {
    // C' = (A' - w' C)/w;  C'' = (A'' - 2 w' C' - w'' C)/w.
    *d1[i] = (A1[i] - A1[3] * *cx[i]) / A[3];
    *d2[i] = (A2[i] - 2 * A1[3] * *d1[i] - A2[3] * *cx[i]) / A[3];
  }
  onto_helix(r, u, 2);
  return r;
}

SpeedAndBend speed_and_bend(const RealDerivatives& d) {
  const Real cx = d.d1.y * d.d2.z - d.d1.z * d.d2.y, cy = d.d1.z * d.d2.x - d.d1.x * d.d2.z,
             cz = d.d1.x * d.d2.y - d.d1.y * d.d2.x;
  return {sqrt(d.d1.x * d.d1.x + d.d1.y * d.d1.y + d.d1.z * d.d1.z), sqrt(cx * cx + cy * cy + cz * cz)};
}

}  // namespace nurbs_verify
