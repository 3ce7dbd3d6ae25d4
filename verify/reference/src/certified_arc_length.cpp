#include "nurbs_verify/certified_arc_length.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace nurbs_verify {
namespace {

/// Orders of the speed's series at a piece's midpoint; the next one is the remainder's.
constexpr std::size_t kSpeedOrder = 7;
/// The curve's series needed for it: C' to order kSpeedOrder + 1 takes C to one more.
constexpr std::size_t kCurveTerms = kSpeedOrder + 3;
static_assert(kCurveTerms <= kSeriesTerms);

/// The series of |C'| about X (thin: a midpoint; wide: the whole piece), orders 0 to kSpeedOrder + 1.
Series speed_series(const CertifiedCurve& curve, std::size_t span, double lo, double hi,
                    const std::array<double, 3>& origin) {
  const SeriesVec3 c = curve.series(span, lo, hi, origin, kCurveTerms);
  const std::size_t n = kSpeedOrder + 2;
  const SeriesVec3 d1{derivative(c[0], n), derivative(c[1], n), derivative(c[2], n)};
  return square_root(dot(d1, d1, n), n);
}

/// The integral of t^k over [alpha, beta]: (beta^(k+1) - alpha^(k+1)) / (k + 1).
Interval power_integral(const Interval& alpha, const Interval& beta, std::size_t k) {
  const int e = static_cast<int>(k + 1);
  return (boost::numeric::pow(beta, e) - boost::numeric::pow(alpha, e)) / Interval(static_cast<double>(e));
}

/// An enclosure of the length of the piece [lo, hi] of one span; the Taylor one where the
/// speed's series is bounded, met with the crude [0, (hi - lo) max |C'|].
Interval piece_length(const CertifiedCurve& curve, std::size_t span, double lo, double hi,
                      const std::array<double, 3>& origin) {
  const Interval h = Interval(hi) - Interval(lo);
  const SeriesVec3 over = curve.series(span, lo, hi, origin, 2);
  const Interval speed_over = norm({over[0][1], over[1][1], over[2][1]});
  const Interval crude(0.0, (h * speed_over).upper());
  if (crude.upper() <= kCertifiedArcAbsoluteMm || !(speed_over.lower() > 0)) return crude;
  const double m = lo + (hi - lo) / 2;
  const Series at_m = speed_series(curve, span, m, m, origin);
  const Series remainder = speed_series(curve, span, lo, hi, origin);
  const Interval alpha = Interval(lo) - Interval(m), beta = Interval(hi) - Interval(m);
  Interval sum = remainder[kSpeedOrder + 1] * power_integral(alpha, beta, kSpeedOrder + 1);
  for (std::size_t k = 0; k <= kSpeedOrder; ++k) sum += at_m[k] * power_integral(alpha, beta, k);
  const double l = std::max(sum.lower(), 0.0), u = std::min(sum.upper(), crude.upper());
  return l <= u ? Interval(l, u) : crude;  // a NaN or a slip: the crude one holds
}

struct Piece {
  std::size_t span;
  double lo, hi;
};

}  // namespace

CertifiedLength certified_arc_length(const CertifiedCurve& curve, double a, double b) {
  const IntervalRounding upward;
  CertifiedLength out;
  std::vector<double> cuts{a};
  for (double k : curve.breakpoints_inside(a, b)) cuts.push_back(k);
  cuts.push_back(b);
  std::vector<Piece> todo;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    if (cuts[i] < cuts[i + 1]) todo.push_back({curve.span_of(cuts[i]), cuts[i], cuts[i + 1]});
  const std::size_t budget = kCertifiedArcPiecesPerSpan * std::max<std::size_t>(todo.size(), 1);
  Interval total(0.0);
  while (!todo.empty()) {
    const Piece p = todo.back();
    todo.pop_back();
    const auto& o = curve.control_point(p.span - curve.degree());  // near every point of the span
    const Interval length = piece_length(curve, p.span, p.lo, p.hi, o);
    ++out.pieces;
    const double m = p.lo + (p.hi - p.lo) / 2;
    const bool decided =
        length.upper() - length.lower() <= kCertifiedArcRelative * length.lower() + kCertifiedArcAbsoluteMm;
    if (decided || out.pieces + todo.size() + 2 > budget || !(m > p.lo && m < p.hi)) {
      total += length;
      continue;
    }
    todo.push_back({p.span, m, p.hi});
    todo.push_back({p.span, p.lo, m});
  }
  out.lo = total.lower();
  out.hi = total.upper();
  return out;
}

}  // namespace nurbs_verify
