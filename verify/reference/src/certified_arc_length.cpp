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

/// The most parts an undecided piece is cut into at once (one wide enclosure says little).
constexpr std::size_t kMostPartsOfAPiece = 8;

/// Whether a piece's enclosure is narrow enough to be accepted.
bool piece_decided(const Interval& length) {
  return length.upper() - length.lower() <= kCertifiedArcRelative * length.lower() + kCertifiedArcAbsoluteMm;
}

/// A piece's length enclosure, and the speed's order it came from (0: the crude bound).
struct PieceLength {
  Interval length;
  std::size_t order = 0;
};

/// An enclosure of the piece's length; the Taylor one where the speed's series is bounded,
/// met with the crude [0, (hi - lo) max |C'|].
PieceLength piece_length(const TaylorPiece& piece) {
  const double lo = piece.lo(), hi = piece.hi();
  if (!(lo < hi)) return {Interval(0.0)};
  const Interval h = Interval(hi) - Interval(lo);
  const SeriesVec3& over = piece.over_piece();
  const Interval speed_over = norm({over[0][1], over[1][1], over[2][1]});
  const Interval crude(0.0, (h * speed_over).upper());
  if (crude.upper() <= kCertifiedArcAbsoluteMm || !(speed_over.lower() > 0)) return {crude};
  const double m = piece.midpoint();
  const Interval alpha = Interval(lo) - Interval(m), beta = Interval(hi) - Interval(m);
  const auto at_order = [&](std::size_t order) -> PieceLength {
    const Interval sum = taylor_length(piece, alpha, beta, order);
    const double l = std::max(sum.lower(), 0.0), u = std::min(sum.upper(), crude.upper());
    if (!(l <= u)) return {crude};  // a NaN or a slip: the crude one holds
    return {Interval(l, u), order};
  };
  // The curve's model order first (the curve's own remainder is negligible there: so, nearly
  // always, is the speed's), the highest before the piece is cut.
  const PieceLength first = at_order(piece.order());
  if (piece_decided(first.length) || piece.order() >= kSpeedOrder) return first;
  return at_order(kSpeedOrder);
}

/// Into how many parts an undecided piece is cut: its Taylor enclosure's width shrinks as
/// h^(n+2) and the tolerance as h, so parts of h (tolerance / width)^(1/(n+1)) each would just
/// pass (no margin: while the series' overestimate dominates, the width shrinks faster than
/// that); halves for a crude bound.
std::size_t parts_for(const PieceLength& p) {
  const Interval& l = p.length;
  const double width = l.upper() - l.lower(), tolerance = kCertifiedArcRelative * l.lower() + kCertifiedArcAbsoluteMm;
  if (p.order == 0 || !(width > 0) || !(tolerance > 0)) return 2;
  const double parts = std::ceil(std::pow(width / tolerance, 1.0 / static_cast<double>(p.order + 1)));
  return static_cast<std::size_t>(std::clamp(parts, 2.0, static_cast<double>(kMostPartsOfAPiece)));
}

}  // namespace

CertifiedLength certified_arc_length(const CertifiedCurve& curve, const std::vector<TaylorPiece>& pieces,
                                     std::size_t pieces_per_span) {
  const IntervalRounding upward;
  CertifiedLength out;
  const std::size_t budget = std::max<std::size_t>(pieces_per_span, 1) * std::max<std::size_t>(pieces.size(), 1);
  std::vector<TaylorPiece> todo;  // parts still to measure
  Interval total(0.0);
  const auto measure = [&](const TaylorPiece& p) {
    const PieceLength length = piece_length(p);
    ++out.pieces;
    const std::size_t parts = std::min(parts_for(length), budget - std::min(budget, out.pieces + todo.size()));
    const double lo = p.lo(), hi = p.hi(), first_cut = lo + (hi - lo) / static_cast<double>(std::max(parts, 2ul));
    if (piece_decided(length.length) || parts < 2 || !(first_cut > lo && first_cut < hi)) {
      total += length.length;
      return;
    }
    for (std::size_t i = parts; i-- > 0;) {  // the last part first: the first is measured next
      const double a = i == 0 ? lo : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(parts);
      const double b = i + 1 == parts ? hi : lo + (hi - lo) * static_cast<double>(i + 1) / static_cast<double>(parts);
      todo.emplace_back(curve, p.span(), a, std::max(a, b), p.origin());
    }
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

CertifiedLength certified_arc_length(const CertifiedCurve& curve, double a, double b, std::size_t pieces_per_span) {
  const IntervalRounding upward;
  // Each piece about its own span's point: a long range's rounding stays local.
  return certified_arc_length(curve, taylor_pieces(curve, a, b, PieceOrigin::kOwnSpan), pieces_per_span);
}

CertifiedLength certified_sum(const std::vector<CertifiedLength>& lengths) {
  const IntervalRounding upward;
  Interval total(0.0);
  CertifiedLength out;
  for (const CertifiedLength& l : lengths) {
    total += Interval(l.lo, l.hi);
    out.pieces += l.pieces;
  }
  out.lo = total.lower();
  out.hi = total.upper();
  return out;
}

}  // namespace nurbs_verify
