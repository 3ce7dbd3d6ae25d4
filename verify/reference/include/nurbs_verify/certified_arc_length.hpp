#pragma once
// The certified arc length of C over [a, b]: an enclosure [lo, hi] of the integral of |C'(u)|.
// What it proves: the true length lies in [lo, hi]. Each piece [l, h] (inside one knot span,
// where the speed is analytic) about its midpoint m: the speed's Taylor series to order n at m
// integrated term by term, plus its order n + 1 coefficient enclosed over the whole piece times
// the integral of t^(n+1) each side of m (the Lagrange remainder: t^(n+1) keeps its sign there,
// so the integral mean value theorem holds); n the piece's model order, 7 where that is too wide;
// the series come from the curve's (certified_curve.hpp) by series arithmetic
// (certified_series.hpp). A piece too wide to decide is cut; one whose speed may vanish
// (a point, a cusp) is bounded by [0, (h - l) max |C'|], which is an answer. Work is bounded:
// kCertifiedArcPiecesPerSpan pieces per knot span met, then what was reached.

#include <cstddef>
#include <type_traits>
#include <vector>

#include "nurbs_verify/certified_curve.hpp"
#include "nurbs_verify/certified_model.hpp"

namespace nurbs_verify {

/// A piece is accepted when its enclosure is at most this wide relative to its own length...
inline constexpr double kCertifiedArcRelative = 5e-13;
/// ...plus its share, by parameter, of this much of the range's chord (a piece about a zero of
/// the speed, whose own length vanishes, gets its share)...
inline constexpr double kCertifiedArcSharedRelative = 4e-13;
/// ...and of this, mm (a point curve's). All pieces together then stay within a decided length
/// (kDecidedLengthRelative = 1e-12 relative plus 1e-15 mm, certified_step.hpp), however many.
inline constexpr double kCertifiedArcAbsoluteMm = 5e-16;
/// Pieces one call may evaluate per knot span it meets: the bound on its work.
inline constexpr std::size_t kCertifiedArcPiecesPerSpan = 512;
/// A length a step's budget left open is measured again in doubles with this many (near a light
/// weight or a stationary run a step can need a little more than 512) before the wide arithmetic.
inline constexpr std::size_t kDeepArcPiecesPerSpan = 4096;
/// The same in the wide arithmetic, which is tried where doubles did not decide and costs about
/// 30 times as much a piece.
inline constexpr std::size_t kWideArcPiecesPerSpan = 16;
/// Pieces a knot span of the whole curve's length may take: measured once a run, not once a step,
/// where a long span's 1e-12 relative can need more than a step's budget.
inline constexpr std::size_t kWholeLengthPiecesPerSpan = 8192;
/// The budget of one arithmetic: Interval's or the wide one's.
template <class I>
constexpr std::size_t arc_budget() {
  return std::is_same_v<I, Interval> ? kCertifiedArcPiecesPerSpan : kWideArcPiecesPerSpan;
}

struct CertifiedLength {
  double lo = 0, hi = 0;                                     ///< the length lies in [lo, hi], mm
  std::size_t pieces = 0;                                    ///< pieces evaluated: the work done
  IntervalPrecision precision = IntervalPrecision::kDouble;  ///< the widest arithmetic it needed
};

/// The length of C over [a, b], a <= b in the domain, at most `pieces_per_span` pieces for each
/// knot span it meets (a smaller budget: an enclosure reached sooner, maybe wider), in the
/// arithmetic `precision` names.
CertifiedLength certified_arc_length(const CertifiedCurve& curve, double a, double b,
                                     std::size_t pieces_per_span = kCertifiedArcPiecesPerSpan,
                                     IntervalPrecision precision = IntervalPrecision::kDouble);

/// The length of C over [a, b] as a run uses it: in doubles, then, if too wide to decide, in
/// doubles with kDeepArcPiecesPerSpan (deepened_arc_length), then in the wide arithmetic
/// (kWideArcPiecesPerSpan), each met with the enclosures before it.
CertifiedLength certified_arc_length_widened(const CertifiedCurve& curve, double a, double b,
                                             std::size_t pieces_per_span = kCertifiedArcPiecesPerSpan);

/// `open`, a length of [a, b] too wide to decide, met with a measure in doubles with
/// kDeepArcPiecesPerSpan (none where `pieces_per_span` was already that many).
CertifiedLength deepened_arc_length(const CertifiedCurve& curve, double a, double b, const CertifiedLength& open,
                                    std::size_t pieces_per_span = kCertifiedArcPiecesPerSpan);

/// The length of consecutive ranges from theirs (their sum, rounded outward): a long curve's
/// spans measured apart, on several threads.
CertifiedLength certified_sum(const std::vector<CertifiedLength>& lengths);

/// The same over a step's pieces (taylor_pieces), whose series it reuses.
template <class I>
CertifiedLength certified_arc_length(const CertifiedCurve& curve, const std::vector<TaylorPieceOf<I>>& pieces,
                                     std::size_t pieces_per_span = kCertifiedArcPiecesPerSpan);

}  // namespace nurbs_verify
