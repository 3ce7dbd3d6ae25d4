#include "nurbs_verify/foot_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nurbs_verify {

namespace {

std::array<double, 3> to_double(const RealVec3& p) {
  return {p.x.convert_to<double>(), p.y.convert_to<double>(), p.z.convert_to<double>()};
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
  std::vector<std::array<double, 3>> at(u_.size());
  for (std::size_t i = 0; i < u_.size(); ++i) at[i] = to_double(curve.point(u_[i]));
  for (std::size_t i = 0; i + 1 < u_.size(); ++i) {
    // The curve's distance from its chord, from the midpoint (x 2, and a micrometre-scale
    // floor of rounding): a piece this short is nearly its parabola, whose deviation peaks there.
    const auto mid = to_double(curve.point((u_[i] + u_[i + 1]) / 2));
    const double dev = distance_to_segment(mid, at[i], at[i + 1]);
    pieces_.push_back({at[i], at[i + 1], 2 * dev + 1e-9, i});
  }
}

FootPoint FootPointFinder::refine(const std::array<double, 3>& q, const Real& lo, const Real& hi) const {
  // f(u) = <C - q, C'>, f' = |C'|^2 + <C - q, C''>; Newton kept inside [lo, hi], bisection
  // where it leaves; the best point met is kept (the ends included).
  FootPoint best{lo, distance(curve_.point(lo), q)};
  const FootPoint end{hi, distance(curve_.point(hi), q)};
  if (end.distance < best.distance) best = end;
  Real a = lo, b = hi, u = (lo + hi) / 2;
  for (int step = 0; step < kFootNewtonSteps; ++step) {
    const RealDerivatives d = curve_.derivatives(u);
    const Real ex = d.c.x - q[0], ey = d.c.y - q[1], ez = d.c.z - q[2];
    const Real f = ex * d.d1.x + ey * d.d1.y + ez * d.d1.z;
    const Real fp = d.d1.x * d.d1.x + d.d1.y * d.d1.y + d.d1.z * d.d1.z + ex * d.d2.x + ey * d.d2.y + ez * d.d2.z;
    const Real dist = sqrt(ex * ex + ey * ey + ez * ez);
    if (dist < best.distance) best = {u, dist};
    if (f == 0) break;
    (f < 0 ? a : b) = u;  // the minimum lies where f turns from - to +
    Real next = fp > 0 ? u - f / fp : (a + b) / 2;
    if (!(next > a && next < b)) next = (a + b) / 2;
    if (abs(next - u) <= abs(u) * Real("1e-45") + Real("1e-300")) break;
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
  std::vector<std::pair<FootPoint, std::size_t>> refined;  // with its piece
  std::size_t best = 0;
  for (const auto& [lower, i] : near) {
    if (lower > bound) continue;  // no point of this piece can beat the best piece
    refined.emplace_back(refine(q, u_[pieces_[i].first], u_[pieces_[i].first + 1]), i);
    if (refined.back().first.distance < refined[best].first.distance) best = refined.size() - 1;
  }
  std::vector<FootPoint> out{refined[best].first};
  std::vector<std::size_t> places{refined[best].second};
  const Real tie = refined[best].first.distance + Real(kFootTieMm);
  for (const auto& [f, i] : refined) {
    if (!(f.distance < tie)) continue;
    const bool listed = std::any_of(places.begin(), places.end(), [i = i](std::size_t p) { return i + 1 >= p && i <= p + 1; });
    if (listed) continue;
    out.push_back(f);
    places.push_back(i);
  }
  return out;
}

}  // namespace nurbs_verify
