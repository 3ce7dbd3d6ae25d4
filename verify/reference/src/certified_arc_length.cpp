#include "nurbs_verify/certified_arc_length.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace nurbs_verify {
namespace {

/// The highest order of the speed's series at a piece's midpoint; the next one is the remainder's.
constexpr std::size_t kSpeedOrder = 7;
/// The curve's series needed for it: C' to order kSpeedOrder + 1 takes C to one more.
constexpr std::size_t kCurveTerms = kSpeedOrder + 3;
static_assert(kCurveTerms <= kSeriesTerms);

/// The series of |C'| from C's (orders 0 to order + 1).
Series speed_series(const SeriesVec3& c, std::size_t order) {
  const std::size_t n = order + 2;
  const SeriesVec3 d1{derivative(c[0], n), derivative(c[1], n), derivative(c[2], n)};
  return square_root(dot(d1, d1, n), n);
}

/// The integral of t^k over [alpha, beta]: (beta^(k+1) - alpha^(k+1)) / (k + 1).
Interval power_integral(const Interval& alpha, const Interval& beta, std::size_t k) {
  const int e = static_cast<int>(k + 1);
  return (boost::numeric::pow(beta, e) - boost::numeric::pow(alpha, e)) / Interval(static_cast<double>(e));
}

/// The integral of the speed's series of `order` over [alpha, beta] (about the midpoint), its
/// remainder f_(n)(xi(t)) t^n, f_(n)(xi) in the series over the piece, integrated where t^n keeps
/// one sign (both sides of 0 for an odd n): each side's integral mean value theorem applies.
Interval taylor_length(const TaylorPiece& piece, const Interval& alpha, const Interval& beta, std::size_t order) {
  const Series at_m = speed_series(piece.at_midpoint(), order);
  const Series remainder = speed_series(piece.over_piece(), order);
  const std::size_t n = order + 1;
  const Interval zero(0.0), below(std::min(alpha.lower(), 0.0), std::min(alpha.upper(), 0.0)),
      above(std::max(beta.lower(), 0.0), std::max(beta.upper(), 0.0));  // [alpha, 0] and [0, beta]
  Interval sum = remainder[n] * power_integral(below, zero, n) + remainder[n] * power_integral(zero, above, n);
  for (std::size_t k = 0; k <= order; ++k) sum += at_m[k] * power_integral(alpha, beta, k);
  return sum;
}

/// Whether a piece's enclosure is narrow enough to be accepted.
bool piece_decided(const Interval& length) {
  return length.upper() - length.lower() <= kCertifiedArcRelative * length.lower() + kCertifiedArcAbsoluteMm;
}

/// An enclosure of the piece's length; the Taylor one where the speed's series is bounded,
/// met with the crude [0, (hi - lo) max |C'|].
Interval piece_length(const TaylorPiece& piece) {
  const double lo = piece.lo(), hi = piece.hi();
  if (!(lo < hi)) return Interval(0.0);
  const Interval h = Interval(hi) - Interval(lo);
  const SeriesVec3& over = piece.over_piece();
  const Interval speed_over = norm({over[0][1], over[1][1], over[2][1]});
  const Interval crude(0.0, (h * speed_over).upper());
  if (crude.upper() <= kCertifiedArcAbsoluteMm || !(speed_over.lower() > 0)) return crude;
  const double m = piece.midpoint();
  const Interval alpha = Interval(lo) - Interval(m), beta = Interval(hi) - Interval(m);
  const auto clipped = [&](const Interval& sum) {
    const double l = std::max(sum.lower(), 0.0), u = std::min(sum.upper(), crude.upper());
    return l <= u ? Interval(l, u) : crude;  // a NaN or a slip: the crude one holds
  };
  // The curve's model order first (the curve's own remainder is negligible there: so, nearly
  // always, is the speed's), the highest before the piece is halved.
  const Interval first = clipped(taylor_length(piece, alpha, beta, piece.order()));
  if (piece_decided(first) || piece.order() >= kSpeedOrder) return first;
  return clipped(taylor_length(piece, alpha, beta, kSpeedOrder));
}

}  // namespace

CertifiedLength certified_arc_length(const CertifiedCurve& curve, const std::vector<TaylorPiece>& pieces) {
  const IntervalRounding upward;
  CertifiedLength out;
  const std::size_t budget = kCertifiedArcPiecesPerSpan * std::max<std::size_t>(pieces.size(), 1);
  std::vector<TaylorPiece> todo;  // halves still to measure
  Interval total(0.0);
  const auto measure = [&](const TaylorPiece& p) {
    const Interval length = piece_length(p);
    ++out.pieces;
    const double m = p.midpoint();
    if (piece_decided(length) || out.pieces + todo.size() + 2 > budget || !(m > p.lo() && m < p.hi())) {
      total += length;
      return;
    }
    todo.emplace_back(curve, p.span(), m, p.hi(), p.origin());
    todo.emplace_back(curve, p.span(), p.lo(), m, p.origin());
  };
  for (const TaylorPiece& p : pieces) measure(p);
  while (!todo.empty()) {
    const TaylorPiece p = todo.back();
    todo.pop_back();
    measure(p);
  }
  out.lo = total.lower();
  out.hi = total.upper();
  return out;
}

CertifiedLength certified_arc_length(const CertifiedCurve& curve, double a, double b) {
  const IntervalRounding upward;
  // Each piece about its own span's point: a long range's rounding stays local.
  return certified_arc_length(curve, taylor_pieces(curve, a, b, PieceOrigin::kOwnSpan));
}

}  // namespace nurbs_verify
