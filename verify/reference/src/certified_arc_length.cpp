#include "nurbs_verify/certified_arc_length.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "nurbs_verify/certified_step.hpp"
#include "wide_interval.hpp"

namespace nurbs_verify {
namespace {

/// The highest order of the speed's series at a piece's midpoint; the next one is the remainder's.
constexpr std::size_t kSpeedOrder = 7;
/// The curve's series needed for it: C' to order kSpeedOrder + 1 takes C to one more.
constexpr std::size_t kCurveTerms = kSpeedOrder + 3;
static_assert(kCurveTerms <= kSeriesTerms);

/// The series of |C'| from C's (orders 0 to order + 1).
template <class I>
SeriesOf<I> speed_series(const SeriesVec3Of<I>& c, std::size_t order) {
  const std::size_t n = order + 2;
  const SeriesVec3Of<I> d1{derivative(c[0], n), derivative(c[1], n), derivative(c[2], n)};
  return square_root(dot(d1, d1, n), n);
}

/// The integral of t^k over [alpha, beta]: (beta^(k+1) - alpha^(k+1)) / (k + 1).
template <class I>
I power_integral(const I& alpha, const I& beta, std::size_t k) {
  const int e = static_cast<int>(k + 1);
  return (boost::numeric::pow(beta, e) - boost::numeric::pow(alpha, e)) / I(static_cast<double>(e));
}

/// The integral of the speed's series of `order` over [alpha, beta] (about the midpoint), its
/// remainder f_(n)(xi(t)) t^n, f_(n)(xi) in the series over the piece, integrated where t^n keeps
/// one sign (both sides of 0 for an odd n): each side's integral mean value theorem applies.
template <class I>
I taylor_length(const TaylorPieceOf<I>& piece, const I& alpha, const I& beta, std::size_t order) {
  using B = BoundOf<I>;
  const SeriesOf<I> at_m = speed_series(piece.at_midpoint(), order);
  const SeriesOf<I> remainder = speed_series(piece.over_piece(), order);
  const std::size_t n = order + 1;
  const B z(0);
  const I zero(0.0), below(std::min(alpha.lower(), z), std::min(alpha.upper(), z)),
      above(std::max(beta.lower(), z), std::max(beta.upper(), z));  // [alpha, 0] and [0, beta]
  I sum = remainder[n] * power_integral(below, zero, n) + remainder[n] * power_integral(zero, above, n);
  for (std::size_t k = 0; k <= order; ++k) sum += at_m[k] * power_integral(alpha, beta, k);
  return sum;
}

/// The most parts an undecided piece is cut into at once (one wide enclosure says little).
constexpr std::size_t kMostPartsOfAPiece = 8;

/// Whether a piece's enclosure is narrow enough to be accepted.
template <class I>
bool piece_decided(const I& length) {
  return length.upper() - length.lower() <= kCertifiedArcRelative * length.lower() + kCertifiedArcAbsoluteMm;
}

/// A piece's length enclosure, and the speed's order it came from (0: the crude bound).
template <class I>
struct PieceLength {
  I length;
  std::size_t order = 0;
};

/// An enclosure of the piece's length; the Taylor one where the speed's series is bounded,
/// met with the crude [0, (hi - lo) max |C'|].
template <class I>
PieceLength<I> piece_length(const TaylorPieceOf<I>& piece) {
  using B = BoundOf<I>;
  const double lo = piece.lo(), hi = piece.hi();
  if (!(lo < hi)) return {I(0.0)};
  const I h = I(hi) - I(lo);
  const SeriesVec3Of<I>& over = piece.over_piece();
  const I speed_over = norm(Vec3Of<I>{over[0][1], over[1][1], over[2][1]});
  const I crude(B(0), (h * speed_over).upper());
  if (crude.upper() <= kCertifiedArcAbsoluteMm || !(speed_over.lower() > 0)) return {crude};
  const double m = piece.midpoint();
  const I alpha = I(lo) - I(m), beta = I(hi) - I(m);
  const auto at_order = [&](std::size_t order) -> PieceLength<I> {
    const I sum = taylor_length(piece, alpha, beta, order);
    const B l = std::max(sum.lower(), B(0)), u = std::min(sum.upper(), crude.upper());
    if (!(l <= u)) return {crude};  // a NaN or a slip: the crude one holds
    return {I(l, u), order};
  };
  // The curve's model order first (the curve's own remainder is negligible there: so, nearly
  // always, is the speed's), the highest before the piece is cut.
  const PieceLength<I> first = at_order(piece.order());
  if (piece_decided(first.length) || piece.order() >= kSpeedOrder) return first;
  return at_order(kSpeedOrder);
}

/// Into how many parts an undecided piece is cut: its Taylor enclosure's width shrinks as
/// h^(n+2) and the tolerance as h, so parts of h (tolerance / width)^(1/(n+1)) each would just
/// pass (no margin: while the series' overestimate dominates, the width shrinks faster than
/// that); halves for a crude bound.
template <class I>
std::size_t parts_for(const PieceLength<I>& p) {
  const I& l = p.length;
  const double width = nearest_double(l.upper() - l.lower()),
               tolerance = nearest_double(kCertifiedArcRelative * l.lower() + kCertifiedArcAbsoluteMm);
  if (p.order == 0 || !(width > 0) || !(tolerance > 0)) return 2;
  const double parts = std::ceil(std::pow(width / tolerance, 1.0 / static_cast<double>(p.order + 1)));
  return static_cast<std::size_t>(std::clamp(parts, 2.0, static_cast<double>(kMostPartsOfAPiece)));
}

}  // namespace

template <class I>
CertifiedLength certified_arc_length(const CertifiedCurve& curve, const std::vector<TaylorPieceOf<I>>& pieces,
                                     std::size_t pieces_per_span) {
  const IntervalRounding upward;
  CertifiedLength out;
  const std::size_t budget = std::max<std::size_t>(pieces_per_span, 1) * std::max<std::size_t>(pieces.size(), 1);
  std::vector<TaylorPieceOf<I>> todo;  // parts still to measure
  I total(0.0);
  const auto measure = [&](const TaylorPieceOf<I>& p) {
    const PieceLength<I> length = piece_length(p);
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
  for (const TaylorPieceOf<I>& p : pieces) measure(p);
  while (!todo.empty()) {
    const TaylorPieceOf<I> p = todo.back();
    todo.pop_back();
    measure(p);
  }
  out.lo = round_down(total.lower());
  out.hi = round_up(total.upper());
  return out;
}
template CertifiedLength certified_arc_length(const CertifiedCurve&, const std::vector<TaylorPieceOf<Interval>>&,
                                              std::size_t);
template CertifiedLength certified_arc_length(const CertifiedCurve&, const std::vector<TaylorPieceOf<WideInterval>>&,
                                              std::size_t);

CertifiedLength certified_arc_length(const CertifiedCurve& curve, double a, double b, std::size_t pieces_per_span,
                                     IntervalPrecision precision) {
  const IntervalRounding upward;
  // Each piece about its own span's point: a long range's rounding stays local.
  if (precision == IntervalPrecision::kWide)
    return certified_arc_length(curve, taylor_pieces<WideInterval>(curve, a, b, PieceOrigin::kOwnSpan),
                                pieces_per_span);
  return certified_arc_length(curve, taylor_pieces(curve, a, b, PieceOrigin::kOwnSpan), pieces_per_span);
}

CertifiedLength certified_arc_length_widened(const CertifiedCurve& curve, double a, double b) {
  const CertifiedLength doubles = certified_arc_length(curve, a, b);
  if (decides_length({doubles.lo, doubles.hi})) return doubles;
  const CertifiedLength wide = certified_arc_length(curve, a, b, kWideArcPiecesPerSpan, IntervalPrecision::kWide);
  const Enclosure both = meet({doubles.lo, doubles.hi}, {wide.lo, wide.hi});
  return {both.lo, both.hi, doubles.pieces + wide.pieces, IntervalPrecision::kWide};
}

CertifiedLength certified_sum(const std::vector<CertifiedLength>& lengths) {
  const IntervalRounding upward;
  Interval total(0.0);
  CertifiedLength out;
  for (const CertifiedLength& l : lengths) {
    total += Interval(l.lo, l.hi);
    out.pieces += l.pieces;
    if (l.precision == IntervalPrecision::kWide) out.precision = IntervalPrecision::kWide;
  }
  out.lo = total.lower();
  out.hi = total.upper();
  return out;
}

}  // namespace nurbs_verify
