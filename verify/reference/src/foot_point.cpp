#include "nurbs_verify/foot_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nurbs_verify {

namespace {

std::array<double, 3> to_double(const RealVec3& p) {
  return {p.x.convert_to<double>(), p.y.convert_to<double>(), p.z.convert_to<double>()};
}

/// Where q projects on the segment a-b, as a fraction of it (0 for a segment of no length).
double chord_parameter(const std::array<double, 3>& q, const std::array<double, 3>& a, const std::array<double, 3>& b) {
  double len2 = 0, t = 0;
  for (int i = 0; i < 3; ++i) len2 += (b[i] - a[i]) * (b[i] - a[i]), t += (b[i] - a[i]) * (q[i] - a[i]);
  return len2 > 0 ? std::clamp(t / len2, 0.0, 1.0) : 0.0;
}

double distance_to_segment(const std::array<double, 3>& q, const std::array<double, 3>& a,
                           const std::array<double, 3>& b) {
  double ab[3], aq[3], len2 = 0, t = 0;
  for (int i = 0; i < 3; ++i) ab[i] = b[i] - a[i], aq[i] = q[i] - a[i], len2 += ab[i] * ab[i], t += ab[i] * aq[i];
  t = len2 > 0 ? std::clamp(t / len2, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += (aq[i] - t * ab[i]) * (aq[i] - t * ab[i]);
  return std::sqrt(d2);
}

Real distance(const RealVec3& c, const std::array<double, 3>& q) {
  const Real dx = c.x - q[0], dy = c.y - q[1], dz = c.z - q[2];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

/// Newton steps on one interval before it is settled by its best point.
constexpr int kFootNewtonSteps = 100;

}  // namespace

FootPointFinder::FootPointFinder(const ReferenceCurve& curve) : curve_(curve) {
  const auto& bp = curve.breakpoints();
  u_.push_back(bp.front());
  for (std::size_t k = 0; k + 1 < bp.size(); ++k)
    for (int j = 1; j <= kFootSearchPiecesPerSpan; ++j)
      u_.push_back(j == kFootSearchPiecesPerSpan ? bp[k + 1]
                                                 : bp[k] + (bp[k + 1] - bp[k]) * j / kFootSearchPiecesPerSpan);
  std::vector<std::array<double, 3>> at(u_.size()), tangent(u_.size());
  for (std::size_t i = 0; i < u_.size(); ++i) {
    const RealDerivatives d = curve.derivatives(u_[i]);
    at[i] = to_double(d.c);
    tangent[i] = to_double(d.d1);
  }
  // Where C' may jump (a knot of multiplicity >= p), a tangent is one-sided: no sign test there.
  std::vector<bool> corner(u_.size(), false);
  const auto& mult = curve.breakpoint_multiplicity();
  for (std::size_t k = 1; k + 1 < bp.size(); ++k)
    corner[k * kFootSearchPiecesPerSpan] = mult[k] >= static_cast<int>(curve.degree());
  for (std::size_t i = 0; i + 1 < u_.size(); ++i) {
    // The curve's distance from its chord, from the midpoint (x 2, and a micrometre-scale
    // floor of rounding): a piece this short is nearly its parabola, whose deviation peaks there.
    const auto mid = to_double(curve.point((u_[i] + u_[i + 1]) / 2));
    const double dev = distance_to_segment(mid, at[i], at[i + 1]);
    pieces_.push_back({at[i], at[i + 1], tangent[i], tangent[i + 1], (u_[i + 1] - u_[i]).convert_to<double>(),
                       2 * dev + 1e-9, i, !corner[i] && !corner[i + 1], i == 0, i + 2 == u_.size()});
  }
}

FootPointFinder::Minimum FootPointFinder::where_minimum(const Piece& p, const std::array<double, 3>& q) {
  // f = <C - q, C'> at each end, in double; trusted only well away from 0.
  double fa = 0, fb = 0, na = 0, nb = 0, ta = 0, tb = 0;
  for (int i = 0; i < 3; ++i) {
    fa += (p.a[i] - q[i]) * p.ta[i], fb += (p.b[i] - q[i]) * p.tb[i];
    na += (p.a[i] - q[i]) * (p.a[i] - q[i]), nb += (p.b[i] - q[i]) * (p.b[i] - q[i]);
    ta += p.ta[i] * p.ta[i], tb += p.tb[i] * p.tb[i];
  }
  if (!p.sign_test) return Minimum::kUnsure;
  // Trusted beyond 1e-6 of |C - q| |C'| and far beyond the rounding of the points in double
  // (1e-12 of their size: a sample on the curve is 1e-14 mm from it, C - q mostly rounding).
  double size = 1;
  for (int i = 0; i < 3; ++i) size = std::max({size, std::abs(q[i]), std::abs(p.a[i]), std::abs(p.b[i])});
  const double trust_a = (1e-6 * std::sqrt(na) + 1e-12 * size) * std::sqrt(ta);
  const double trust_b = (1e-6 * std::sqrt(nb) + 1e-12 * size) * std::sqrt(tb);
  const bool rises_at_a = fa > trust_a, falls_at_b = fb < -trust_b;
  if (rises_at_a && falls_at_b) return na <= nb ? Minimum::kAtStart : Minimum::kAtEnd;
  if (rises_at_a) return Minimum::kAtStart;
  if (falls_at_b) return Minimum::kAtEnd;
  return fa < -trust_a && fb > trust_b ? Minimum::kInside : Minimum::kUnsure;
}

double FootPointFinder::hermite_guess(const Piece& p, const std::array<double, 3>& q, double s) {
  // Newton in double on the cubic Hermite of the piece's ends and tangents (the curve to
  // O(h^4)): a start a few Newton steps in 50 digits from the root instead of ten.
  for (int step = 0; step < 8; ++step) {
    const double s2 = s * s, s3 = s2 * s;
    const double h[4] = {2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2};
    const double d[4] = {6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s};
    const double dd[4] = {12 * s - 6, 6 * s - 4, -12 * s + 6, 6 * s - 2};
    double g = 0, gp = 0;
    for (int i = 0; i < 3; ++i) {
      const double A = p.a[i], B = p.b[i], TA = p.h * p.ta[i], TB = p.h * p.tb[i];
      const double e = h[0] * A + h[1] * TA + h[2] * B + h[3] * TB - q[i];
      const double v = d[0] * A + d[1] * TA + d[2] * B + d[3] * TB;
      const double w = dd[0] * A + dd[1] * TA + dd[2] * B + dd[3] * TB;
      g += e * v, gp += v * v + e * w;
    }
    if (!(gp > 0)) break;
    s = std::clamp(s - g / gp, 0.0, 1.0);
  }
  return s;
}

FootPoint FootPointFinder::refine(const std::array<double, 3>& q, const Piece& p, Minimum where) const {
  // f(u) = <C - q, C'> is half the derivative of |C - q|^2: an interior minimum needs f(lo) < 0 < f(hi),
  // else the closer end is the piece's closest point (a piece is short enough for one minimum).
  const Real &lo = u_[p.first], &hi = u_[p.first + 1];
  struct At {
    Real f, fp, dist;
  };
  const auto at = [&](const Real& u) {
    const RealDerivatives d = curve_.derivatives(u);
    const Real ex = d.c.x - q[0], ey = d.c.y - q[1], ez = d.c.z - q[2];
    return At{ex * d.d1.x + ey * d.d1.y + ez * d.d1.z,
              d.d1.x * d.d1.x + d.d1.y * d.d1.y + d.d1.z * d.d1.z + ex * d.d2.x + ey * d.d2.y + ez * d.d2.z,
              sqrt(ex * ex + ey * ey + ez * ez)};
  };
  const double t = chord_parameter(q, p.a, p.b);
  Real a = lo, b = hi;
  FootPoint best{lo, Real(std::numeric_limits<double>::infinity())};
  Real u = lo + (hi - lo) * Real(std::clamp(t, 0.0625, 0.9375));
  if (where == Minimum::kInside) {
    u = lo + (hi - lo) * Real(std::clamp(hermite_guess(p, q, t), 1e-3, 1 - 1e-3));
  } else {
    const At at_lo = at(lo), at_hi = at(hi);
    best = at_hi.dist < at_lo.dist ? FootPoint{hi, at_hi.dist} : FootPoint{lo, at_lo.dist};
    if (!(at_lo.f < 0 && at_hi.f > 0)) return best;
  }
  // Newton kept inside the bracket [a, b] (bisection where it leaves); the best point met is kept.
  for (int step = 0; step < kFootNewtonSteps; ++step) {
    const At x = at(u);
    if (x.dist < best.distance) best = {u, x.dist};
    if (x.f == 0) break;
    (x.f < 0 ? a : b) = u;  // the minimum lies where f turns from - to +
    Real next = x.fp > 0 ? u - x.f / x.fp : (a + b) / 2;
    if (!(next > a && next < b)) next = (a + b) / 2;
    // Newton's step is u's error: 1e-25 of u is far below what a double of the foot or of an arc shows.
    if (abs(next - u) <= abs(u) * Real("1e-25") + Real("1e-300")) break;
    u = next;
  }
  return best;
}

FootPoint FootPointFinder::closest(const std::array<double, 3>& q) const { return closest_ties(q).front(); }

std::vector<FootPoint> FootPointFinder::closest_ties(const std::array<double, 3>& q) const {
  double bound = std::numeric_limits<double>::infinity();  // the best piece's far side
  std::vector<std::pair<double, std::size_t>> near(pieces_.size());
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const double d = distance_to_segment(q, pieces_[i].a, pieces_[i].b);
    near[i] = {d - pieces_[i].deviation, i};
    bound = std::min(bound, d + pieces_[i].deviation);
  }
  // The most promising pieces first: once one is refined, its distance prunes the rest.
  near.erase(std::remove_if(near.begin(), near.end(), [&](const auto& n) { return n.first > bound; }), near.end());
  std::sort(near.begin(), near.end());
  std::vector<std::pair<FootPoint, std::size_t>> refined;  // with its piece
  std::size_t best = 0;
  for (const auto& [lower, i] : near) {
    if (!refined.empty() && lower > refined[best].first.distance.convert_to<double>() + kFootTieMm) break;
    const Piece& p = pieces_[i];
    // A piece whose closest point is clearly an end leaves it to its neighbour, unless the end
    // is the domain's.
    if (const Minimum where = where_minimum(p, q); where == Minimum::kAtStart || where == Minimum::kAtEnd) {
      const bool start = where == Minimum::kAtStart;
      if (!(start ? p.domain_start : p.domain_end)) continue;
      const Real& u = start ? u_[p.first] : u_[p.first + 1];
      refined.emplace_back(FootPoint{u, distance(curve_.point(u), q)}, i);
    } else {
      refined.emplace_back(refine(q, p, where), i);
    }
    if (refined.back().first.distance < refined[best].first.distance) best = refined.size() - 1;
  }
  if (refined.empty()) {  // every piece left its closest point to a neighbour: refine them all
    for (const auto& [lower, i] : near) {
      refined.emplace_back(refine(q, pieces_[i], Minimum::kUnsure), i);
      if (refined.back().first.distance < refined[best].first.distance) best = refined.size() - 1;
    }
  }
  std::vector<FootPoint> out{refined[best].first};
  std::vector<std::size_t> places{refined[best].second};
  const Real tie = refined[best].first.distance + Real(kFootTieMm);
  for (const auto& [f, i] : refined) {
    if (!(f.distance < tie)) continue;
    const bool listed =
        std::any_of(places.begin(), places.end(), [i = i](std::size_t p) { return i + 1 >= p && i <= p + 1; });
    if (listed) continue;
    out.push_back(f);
    places.push_back(i);
  }
  return out;
}

}  // namespace nurbs_verify
