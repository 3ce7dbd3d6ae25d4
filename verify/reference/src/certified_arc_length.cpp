#include "nurbs_verify/certified_arc_length.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "nurbs_verify/certified_step.hpp"
#include "pairwise_sum.hpp"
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
/// Parts of a piece whose speed's series was wider than its polygon (parts_for).
constexpr std::size_t kMovingCrudeParts = 4;

static_assert(kCertifiedArcRelative + kCertifiedArcSharedRelative < kDecidedLengthRelative &&
              kCertifiedArcAbsoluteMm < kDecidedLengthAbsoluteMm);

/// How wide a piece's enclosure may be (kCertifiedArcRelative and the shares after it).
struct PieceTolerance {
  double per_u = 0;  ///< mm of width per unit of parameter
  template <class I>
  BoundOf<I> of(const I& length, double lo, double hi) const {
    return kCertifiedArcRelative * length.lower() + BoundOf<I>(per_u * (hi - lo));
  }
};

/// Whether a piece's enclosure is narrow enough to be accepted.
template <class I>
bool piece_decided(const I& length, double lo, double hi, const PieceTolerance& tolerance) {
  return length.upper() - length.lower() <= tolerance.of(length, lo, hi);
}

/// A piece's length enclosure, and the speed's order it came from (0: the crude bound).
template <class I>
struct PieceLength {
  I length;
  std::size_t order = 0;
  bool moving = false;  ///< the speed is bounded away from 0 over the piece
};

/// The piece's length between its chord and its Bezier polygon: a rational Bezier piece with
/// positive weights is the limit of corner-cutting subdivision (each new point on a side of the
/// polygon before it), so no longer than its polygon, and no shorter than its chord. Where the
/// speed vanishes this is the answer (CertifiedZeros.StepsWhereTheSpeedVanishes...);
/// the upper end is met with (hi - lo) max |C'|.
template <class I>
I polygon_length(const TaylorPieceOf<I>& piece, const I& h, const I& speed_over) {
  using B = BoundOf<I>;
  const auto points = piece.hull(piece.lo(), piece.hi());
  const std::size_t p = piece.degree();
  I polygon(0.0);
  for (std::size_t i = 0; i < p; ++i) polygon += norm(points[i + 1] - points[i]);
  const B chord = norm(points[p] - points[0]).lower();
  const B upper = std::min(polygon.upper(), (h * speed_over).upper());
  if (!(chord <= upper)) return I(B(0), (h * speed_over).upper());  // a NaN: the speed's bound alone
  return I(std::max(chord, B(0)), upper);
}

/// The highest order of C' a reduced model reaches: C's series holds orders 0 to kSeriesTerms - 1.
constexpr std::size_t kReducedOrder = kSeriesTerms - 2;
/// The most leading orders of C' a reduced model sets aside (a zero of the speed of order 3).
constexpr std::size_t kMostVanishingOrders = 3;

/// The piece's length from a model of C' about one of its ends, u0, at a zero of the speed there
/// (a stationary end, a run of equal points ending at a knot): with s the distance from u0 and
/// e_k = C'^(k)(u0) / k! (sign-adjusted), C'(u0 +- s) = S(s) + s^j E(s), S the j orders that
/// vanish (their enclosures hold 0), E(s) = P(s) + r s^N, P the next N orders and r the order
/// j + N over the piece (Lagrange). So |C'| lies within s^j |P| +- (|S| + |r| s^(j+N)), and
/// |P| = sqrt(P . P), which keeps clear of 0 near u0, is a Taylor series about u0 whose next
/// coefficient over the piece is its remainder: s^j keeps its sign, so the integral mean value
/// theorem applies (CertifiedZeros.StepsWhereTheSpeedVanishesAreDecidedAndHoldTheFiftyDigitFigures).
template <class I>
I reduced_length(const TaylorPieceOf<I>& piece, bool about_hi, std::size_t vanishing) {
  using B = BoundOf<I>;
  const double u0 = about_hi ? piece.hi() : piece.lo();
  const I h = I(piece.hi()) - I(piece.lo());
  const SeriesVec3Of<I> at = piece.series_at(u0);
  const SeriesVec3Of<I>& over = piece.over_piece();
  const std::size_t j = vanishing, N = kReducedOrder - j;
  // e_k = (+-1)^k C'^(k)(u0) / k!: the series in s >= 0 on the piece's side of u0.
  std::array<Vec3Of<I>, kReducedOrder + 1> e;
  for (std::size_t k = 0; k <= kReducedOrder; ++k) {
    const I sign((about_hi && k % 2) ? -1.0 : 1.0), factor(static_cast<double>(k + 1));
    e[k] = {sign * factor * at[0][k + 1], sign * factor * at[1][k + 1], sign * factor * at[2][k + 1]};
  }
  const auto power = [](const I& x, std::size_t n) { return boost::numeric::pow(x, static_cast<int>(n)); };
  // The orders set aside, and the remainder of E: their integrals' bounds.
  I slack(0.0);
  for (std::size_t k = 0; k < j; ++k) slack += I(norm(e[k]).upper()) * power(h, k + 1) / I(static_cast<double>(k + 1));
  const I factor_r(static_cast<double>(j + N + 1));
  const I r =
      norm(Vec3Of<I>{factor_r * over[0][j + N + 1], factor_r * over[1][j + N + 1], factor_r * over[2][j + N + 1]});
  slack += I(r.upper()) * power(h, j + N + 1) / I(static_cast<double>(j + N + 1));
  // P's series about s = 0 (its own coefficients) and about every s of [0, h] (Horner on the box).
  SeriesVec3Of<I> p0{zero_series<I>(), zero_series<I>(), zero_series<I>()}, p_box = p0;
  const I s_box(B(0), h.upper());
  for (std::size_t n = 0; n < N; ++n) {
    const Vec3Of<I>& c = e[j + n];
    p0[0][n] = c.x, p0[1][n] = c.y, p0[2][n] = c.z;
  }
  for (int c = 0; c < 3; ++c)
    for (std::size_t n = 0; n < N; ++n) {  // P_n(x) = sum_{m >= n} binom(m, n) P_m x^(m - n)
      I sum(0.0), binomial(1.0);
      for (std::size_t m = n; m < N; ++m) {
        if (m > n) binomial = binomial * I(static_cast<double>(m)) / I(static_cast<double>(m - n));
        sum += binomial * p0[c][m] * power(s_box, m - n);
      }
      p_box[c][n] = sum;
    }
  const std::size_t M = N - 1;  // |P|'s orders 0..M at 0, M + 1 over the box
  const SeriesOf<I> f0 = square_root(dot(p0, p0, M + 2), M + 2), f_box = square_root(dot(p_box, p_box, M + 2), M + 2);
  I integral(0.0);
  for (std::size_t n = 0; n <= M; ++n) integral += f0[n] * power(h, n + j + 1) / I(static_cast<double>(n + j + 1));
  integral += f_box[M + 1] * power(h, M + j + 2) / I(static_cast<double>(M + j + 2));
  const I out = integral + I(-slack.upper(), slack.upper());
  return I(std::max(out.lower(), B(0)), out.upper());
}

/// The narrowest reduced model of the piece (either end, 1 to kMostVanishingOrders orders set
/// aside) met with `bound`; `bound` where none narrows it.
template <class I>
I reduced_length_met(const TaylorPieceOf<I>& piece, const I& bound) {
  using B = BoundOf<I>;
  I best = bound;
  for (bool about_hi : {false, true})
    for (std::size_t j = 1; j <= kMostVanishingOrders; ++j) {
      const I r = reduced_length(piece, about_hi, j);
      const B l = std::max(best.lower(), r.lower()), u = std::min(best.upper(), r.upper());
      if (l <= u) best = I(l, u);  // a NaN or a disjoint slip leaves best as it was
    }
  return best;
}

/// An enclosure of the piece's length; the Taylor one where the speed's series is bounded,
/// met with its chord and polygon (polygon_length).
template <class I>
PieceLength<I> piece_length(const TaylorPieceOf<I>& piece, const PieceTolerance& tolerance) {
  using B = BoundOf<I>;
  const double lo = piece.lo(), hi = piece.hi();
  if (!(lo < hi)) return {I(0.0)};
  const I h = I(hi) - I(lo);
  const SeriesVec3Of<I>& over = piece.over_piece();
  const I speed_over = norm(Vec3Of<I>{over[0][1], over[1][1], over[2][1]});
  const I by_speed(B(0), (h * speed_over).upper());
  if (piece_decided(by_speed, lo, hi, tolerance)) return {by_speed};
  if (!(speed_over.lower() > 0)) {
    const I polygon = polygon_length(piece, h, speed_over);
    if (piece_decided(polygon, lo, hi, tolerance)) return {polygon};
    return {reduced_length_met(piece, polygon)};
  }
  const double m = piece.midpoint();
  const I alpha = I(lo) - I(m), beta = I(hi) - I(m);
  const auto at_order = [&](std::size_t order) -> PieceLength<I> {
    const I sum = taylor_length(piece, alpha, beta, order);
    const B l = std::max(sum.lower(), B(0)), u = std::min(sum.upper(), by_speed.upper());
    if (!(l <= u)) return {by_speed};  // a NaN or a slip: the crude one holds
    return {I(l, u), order};
  };
  // The curve's model order first (the curve's own remainder is negligible there: so, nearly
  // always, is the speed's), the highest before the piece is cut, met with its polygon then.
  const PieceLength<I> first = at_order(piece.order());
  if (piece_decided(first.length, lo, hi, tolerance)) return first;
  PieceLength<I> best = piece.order() >= kSpeedOrder ? first : at_order(kSpeedOrder);
  if (piece_decided(best.length, lo, hi, tolerance)) return best;
  const I polygon = polygon_length(piece, h, speed_over);
  const B l = std::max(best.length.lower(), polygon.lower()), u = std::min(best.length.upper(), polygon.upper());
  if (l <= u && u - l < best.length.upper() - best.length.lower()) {
    if (polygon.upper() - polygon.lower() < best.length.upper() - best.length.lower()) best.order = 0;
    best.length = I(l, u);
  }
  best.moving = true;
  return best;
}

/// Into how many parts an undecided piece is cut: its Taylor enclosure's width shrinks as
/// h^(n+2) and the tolerance as h, so parts of h (tolerance / width)^(1/(n+1)) each would just
/// pass (no margin: while the series' overestimate dominates, the width shrinks faster than
/// that); halves for a crude bound.
template <class I>
std::size_t parts_for(const PieceLength<I>& p, double lo, double hi, const PieceTolerance& allowed) {
  const I& l = p.length;
  const double width = nearest_double(l.upper() - l.lower()), tolerance = nearest_double(allowed.of(l, lo, hi));
  // A moving piece whose series is wider than its polygon is wider than their radius of
  // convergence (a light weight's pole nearby): quarters reach it in half the evaluations.
  if (p.order == 0 && p.moving) return kMovingCrudeParts;
  if (p.order == 0 || !(width > 0) || !(tolerance > 0)) return 2;
  const double parts = std::ceil(std::pow(width / tolerance, 1.0 / static_cast<double>(p.order + 1)));
  return static_cast<std::size_t>(std::clamp(parts, 2.0, static_cast<double>(kMostPartsOfAPiece)));
}

/// Where in the piece the speed is least, if inside (Newton on C' . C'' from its midpoint, in
/// doubles: a guess, which proves nothing): an undecided piece cut there has a zero of the speed
/// (a cusp) at an end of each part, where a reduced model encloses it (CertifiedZeros.StepsWhereTheSpeedVanishes...).
template <class I>
std::optional<double> slowest_point(const TaylorPieceOf<I>& piece) {
  const double lo = piece.lo(), hi = piece.hi();
  double u = lo + (hi - lo) / 2;
  for (int step = 0; step < 8; ++step) {
    const CertifiedPointOf<I> at = piece.evaluate(u, u, 2, false);
    const double g1 = nearest_double(median(dot(at.d1, at.d2))), g2 = nearest_double(median(dot(at.d2, at.d2)));
    if (!(g2 > 0)) return std::nullopt;
    const double next = u - g1 / g2;
    if (!(next > lo && next < hi)) return std::nullopt;
    if (next == u) break;
    u = next;
  }
  return u;
}

/// The share of the tolerance each piece of `pieces` gets: the range's length is at least its
/// pieces' chords.
template <class I>
PieceTolerance range_tolerance(const std::vector<TaylorPieceOf<I>>& pieces) {
  I chords(0.0);
  double range = 0;
  for (const TaylorPieceOf<I>& p : pieces) {
    chords += norm(p.evaluate_at(p.hi()).c - p.evaluate_at(p.lo()).c);
    range += p.hi() - p.lo();
  }
  return {range > 0 ? nearest_double(kCertifiedArcSharedRelative * chords.lower() + kCertifiedArcAbsoluteMm) / range
                    : 0};
}

/// A measured piece still open to cutting: its enclosure, and the width per unit of parameter of
/// the piece it was cut from (cutting that no longer narrows goes to the wide arithmetic).
template <class I>
struct OpenPiece {
  TaylorPieceOf<I> piece;
  PieceLength<I> length;
  double width;    ///< mm: the widest piece is cut first
  double allowed;  ///< mm: its share of the range's tolerance
  bool operator<(const OpenPiece& o) const { return width < o.width; }
};

// The range is decided when its pieces' widths sum to at most their tolerances' sum: the widest
// piece is cut first, so the budget goes where the width is, not to pieces already narrow
// enough for the sum (CertifiedTier.SeededRandomCurvesStepsHoldTheFiftyDigitFigures).
template <class I>
CertifiedLength measure_pieces(const CertifiedCurve& curve, const std::vector<TaylorPieceOf<I>>& pieces,
                               std::size_t pieces_per_span, const PieceTolerance& tolerance) {
  CertifiedLength out;
  const std::size_t budget = std::max<std::size_t>(pieces_per_span, 1) * std::max<std::size_t>(pieces.size(), 1);
  std::vector<OpenPiece<I>> open;         // a heap, the widest first
  PairwiseSum<I> closed;                  // the sum of the pieces no longer cut
  double width_sum = 0, allowed_sum = 0;  // in doubles: the stopping rule's, not the answer's
  const auto measure = [&](const TaylorPieceOf<I>& p, double parent_width_per_u) {
    const double lo = p.lo(), hi = p.hi();
    PieceLength<I> length = piece_length(p, tolerance);
    ++out.pieces;
    const double measured = nearest_double(length.length.upper() - length.length.lower());
    const double width = std::isnan(measured) ? std::numeric_limits<double>::infinity() : measured,
                 width_per_u = width / (hi - lo);  // a NaN would break the heap's order
    const double allowed = nearest_double(tolerance.of(length.length, lo, hi));
    if constexpr (std::is_same_v<I, Interval>) {
      // Cutting no longer narrows it: doubles' rounding is its width (a near-zero of the speed
      // among fast spans: CertifiedTier.StepsAcrossShortSpansAreDecided). The wide
      // arithmetic measures that part, within its share.
      if (length.order > 0 && !piece_decided(length.length, lo, hi, tolerance) &&
          width_per_u > parent_width_per_u / 2) {
        const CertifiedLength wide =
            measure_pieces(curve, std::vector<TaylorPieceOf<WideInterval>>{{curve, p.span(), lo, hi, p.origin()}},
                           kWideArcPiecesPerSpan, tolerance);
        const Enclosure both =
            meet({round_down(length.length.lower()), round_up(length.length.upper())}, {wide.lo, wide.hi});
        closed.add(I(both.lo, both.hi));
        width_sum += both.hi - both.lo, allowed_sum += allowed;
        out.pieces += wide.pieces;
        out.precision = IntervalPrecision::kWide;
        return;
      }
    }
    if (piece_decided(length.length, lo, hi, tolerance)) {
      closed.add(length.length);
      width_sum += width, allowed_sum += allowed;
      return;
    }
    open.push_back({p, length, width, allowed});
    std::push_heap(open.begin(), open.end());
    width_sum += width, allowed_sum += allowed;
  };
  const auto cut = [&](const OpenPiece<I>& widest) {
    const TaylorPieceOf<I>& p = widest.piece;
    const double lo = p.lo(), hi = p.hi(), width_per_u = widest.width / (hi - lo);
    const std::size_t parts = std::min(parts_for(widest.length, lo, hi, tolerance), budget - out.pieces);
    const double first_cut = lo + (hi - lo) / static_cast<double>(std::max(parts, 2ul));
    if (parts < 2 || !(first_cut > lo && first_cut < hi)) return false;
    width_sum -= widest.width, allowed_sum -= widest.allowed;
    // A crude bound's parts about their own points: where the speed nearly vanishes, the
    // points' rounding is that of their distance from the origin, not of the piece's length.
    const auto origin_at = [&](double a) { return widest.length.order == 0 ? curve.point_near(a) : p.origin(); };
    if (widest.length.order == 0 && parts == 2) {  // a crude bound: cut where the speed may vanish
      const std::optional<double> slowest = slowest_point(p);
      const double margin = (hi - lo) / 16;  // near an end, halving serves better
      if (slowest && *slowest > lo + margin && *slowest < hi - margin) {
        measure(TaylorPieceOf<I>(curve, p.span(), lo, *slowest, origin_at(lo)), width_per_u);
        measure(TaylorPieceOf<I>(curve, p.span(), *slowest, hi, origin_at(*slowest)), width_per_u);
        return true;
      }
    }
    for (std::size_t i = 0; i < parts; ++i) {
      const double a = i == 0 ? lo : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(parts);
      const double b = i + 1 == parts ? hi : lo + (hi - lo) * static_cast<double>(i + 1) / static_cast<double>(parts);
      measure(TaylorPieceOf<I>(curve, p.span(), a, std::max(a, b), origin_at(a)), width_per_u);
    }
    return true;
  };
  for (const TaylorPieceOf<I>& p : pieces) measure(p, std::numeric_limits<double>::infinity());
  while (!open.empty() && width_sum > allowed_sum && out.pieces < budget) {
    std::pop_heap(open.begin(), open.end());
    const OpenPiece<I> widest = open.back();
    open.pop_back();
    if (!cut(widest)) closed.add(widest.length.length);  // its sums stay as they were
  }
  for (const OpenPiece<I>& q : open) closed.add(q.length.length);
  const I total = closed.total();
  out.lo = round_down(total.lower());
  out.hi = round_up(total.upper());
  return out;
}

}  // namespace

template <class I>
CertifiedLength certified_arc_length(const CertifiedCurve& curve, const std::vector<TaylorPieceOf<I>>& pieces,
                                     std::size_t pieces_per_span) {
  const IntervalRounding upward;
  return measure_pieces(curve, pieces, pieces_per_span, range_tolerance(pieces));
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

CertifiedLength deepened_arc_length(const CertifiedCurve& curve, double a, double b, const CertifiedLength& open,
                                    std::size_t pieces_per_span) {
  if (pieces_per_span >= kDeepArcPiecesPerSpan) return open;
  const CertifiedLength deep = certified_arc_length(curve, a, b, kDeepArcPiecesPerSpan);
  const Enclosure both = meet({open.lo, open.hi}, {deep.lo, deep.hi});
  const bool wide = open.precision == IntervalPrecision::kWide || deep.precision == IntervalPrecision::kWide;
  return {both.lo, both.hi, open.pieces + deep.pieces, wide ? IntervalPrecision::kWide : IntervalPrecision::kDouble};
}

CertifiedLength certified_arc_length_widened(const CertifiedCurve& curve, double a, double b,
                                             std::size_t pieces_per_span) {
  CertifiedLength doubles = certified_arc_length(curve, a, b, pieces_per_span);
  if (decides_length({doubles.lo, doubles.hi})) return doubles;
  doubles = deepened_arc_length(curve, a, b, doubles, pieces_per_span);
  if (decides_length({doubles.lo, doubles.hi})) return doubles;
  const CertifiedLength wide = certified_arc_length(curve, a, b, kWideArcPiecesPerSpan, IntervalPrecision::kWide);
  const Enclosure both = meet({doubles.lo, doubles.hi}, {wide.lo, wide.hi});
  return {both.lo, both.hi, doubles.pieces + wide.pieces, IntervalPrecision::kWide};
}

CertifiedLength certified_sum(const std::vector<CertifiedLength>& lengths) {
  const IntervalRounding upward;
  // In pairs: added in a row, a long curve's spans widen the sum by an ulp each, past the 1e-12
  // a length is decided at (CertifiedArcLength.AWholeLengthOfManySpansIsDecidedSpanBySpan).
  PairwiseSum<Interval> total;
  CertifiedLength out;
  for (const CertifiedLength& l : lengths) {
    total.add(Interval(l.lo, l.hi));
    out.pieces += l.pieces;
    if (l.precision == IntervalPrecision::kWide) out.precision = IntervalPrecision::kWide;
  }
  const Interval sum = total.total();
  out.lo = sum.lower();
  out.hi = sum.upper();
  return out;
}

}  // namespace nurbs_verify
