#include "nurbs_verify/certified_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nurbs_verify/certified_arc_length.hpp"
#include "nurbs_verify/certified_chord.hpp"
#include "nurbs_verify/certified_model.hpp"
#include "wide_interval.hpp"

namespace nurbs_verify {

namespace {
double ulp_of(double x) {
  x = std::abs(x);
  return std::nextafter(x, std::numeric_limits<double>::infinity()) - x;
}
}  // namespace

double decided_error_width_mm(double coordinates, double speed, double u) {
  const double width = kDecidedErrorResolutionUlps * std::max(ulp_of(coordinates), speed * ulp_of(u));
  return std::isfinite(width) ? std::max(kDecidedErrorWidthMm, width) : kDecidedErrorWidthMm;
}

bool decides_error(const Enclosure& e, double width_mm) {
  return std::isfinite(e.lo) && std::isfinite(e.hi) && e.hi - e.lo <= width_mm;
}

bool decides_length(const Enclosure& e) {
  return std::isfinite(e.lo) && std::isfinite(e.hi) &&
         e.hi - e.lo <= kDecidedLengthRelative * e.hi + kDecidedLengthAbsoluteMm;
}

Enclosure meet(const Enclosure& a, const Enclosure& b) {
  const double lo = std::max(a.lo, b.lo), hi = std::min(a.hi, b.hi);
  if (std::isnan(a.lo) || std::isnan(a.hi)) return b;
  return lo <= hi ? Enclosure{lo, hi} : a;  // disjoint only through a rounding slip: keep one
}

namespace {

/// A step's length from its pieces; where that is open and the step crosses a knot, again from
/// pieces about their own span's point: the derivative nets' rounding is of the distance to the
/// origin, which a step across a short span takes far from it (CertifiedTier.StepsAcrossShortSpansAreDecided).
template <class I>
Enclosure step_length(const CertifiedCurve& curve, const std::vector<TaylorPieceOf<I>>& pieces, double a, double b,
                      IntervalPrecision& precision) {
  const CertifiedLength arc = certified_arc_length(curve, pieces, arc_budget<I>());
  Enclosure out{arc.lo, arc.hi};
  if (arc.precision == IntervalPrecision::kWide) precision = IntervalPrecision::kWide;  // a part needed it
  if (decides_length(out) || pieces.size() < 2) return out;
  const CertifiedLength own =
      certified_arc_length(curve, taylor_pieces<I>(curve, a, b, PieceOrigin::kOwnSpan), arc_budget<I>());
  if (own.precision == IntervalPrecision::kWide) precision = IntervalPrecision::kWide;
  return meet(out, {own.lo, own.hi});
}

template <class I>
Enclosure enclosure(const I& x) {
  return {round_down(x.lower()), round_up(x.upper())};
}

/// |C'(a)| and |C'(a) x C''(a)| from a's enclosure.
template <class I>
void speed_and_bend(const CertifiedPointOf<I>& at_a, Enclosure& speed, Enclosure& bend) {
  speed = enclosure(norm(at_a.d1));
  bend = enclosure(norm(cross(at_a.d1, at_a.d2)));
}

/// The width a step's errors decide at: the largest coordinate of its spans' control points (what
/// a double evaluation of C rounds) and its speed at a.
double step_error_width(const CertifiedCurve& curve, const Enclosure& speed, double a, double b) {
  double coordinates = 0;
  const std::size_t p = curve.degree();
  for (std::size_t i = curve.span_of(a) - p; i <= curve.span_of(b); ++i)
    for (const double x : curve.control_point(i)) coordinates = std::max(coordinates, std::abs(x));
  return decided_error_width_mm(coordinates, speed.hi, std::max(std::abs(a), std::abs(b)));
}

template <class I>
CertifiedStep step_in(const CertifiedCurve& curve, double a, double b, const std::array<double, 3>& position) {
  const IntervalRounding upward;
  const auto pieces = taylor_pieces<I>(curve, a, b);  // one set of series for every figure
  const CertifiedPointOf<I> at_a = pieces.front().evaluate_at(a), at_b = pieces.back().evaluate_at(b);
  CertifiedStep out;
  out.arc_mm = step_length(curve, pieces, a, b, out.precision);
  const CertifiedChordError chord = certified_chord_error(pieces, at_a.c, at_b.c);
  out.chord_mm = {chord.lo, chord.hi};
  out.chord_at_u = chord.at_u;
  speed_and_bend(at_a, out.speed, out.bend);
  out.eval_error_mm = enclosure(norm(relative_to<I>(position, pieces.front().origin()) - at_b.c));
  out.error_width_mm = step_error_width(curve, out.speed, a, b);
  return out;
}

template <class I>
CertifiedSampleStep sample_step_in(const CertifiedCurve& curve, double a, double b, const std::array<double, 3>& A,
                                   const std::array<double, 3>& B) {
  const IntervalRounding upward;
  const auto pieces = taylor_pieces<I>(curve, a, b);
  CertifiedSampleStep out;
  out.arc_mm = step_length(curve, pieces, a, b, out.precision);
  const auto& o = pieces.front().origin();
  const CertifiedChordError chord =
      certified_chord_error_to_segment(pieces, relative_to<I>(A, o), relative_to<I>(B, o));
  out.chord_mm = {chord.lo, chord.hi};
  out.chord_at_u = chord.at_u;
  speed_and_bend(pieces.front().evaluate_at(a), out.speed, out.bend);
  out.error_width_mm = step_error_width(curve, out.speed, a, b);
  return out;
}

}  // namespace

CertifiedStep certified_step(const CertifiedCurve& curve, double a, double b, const std::array<double, 3>& position,
                             IntervalPrecision precision) {
  return precision == IntervalPrecision::kWide ? step_in<WideInterval>(curve, a, b, position)
                                               : step_in<Interval>(curve, a, b, position);
}

CertifiedSampleStep certified_sample_step(const CertifiedCurve& curve, double a, double b,
                                          const std::array<double, 3>& A, const std::array<double, 3>& B,
                                          IntervalPrecision precision) {
  return precision == IntervalPrecision::kWide ? sample_step_in<WideInterval>(curve, a, b, A, B)
                                               : sample_step_in<Interval>(curve, a, b, A, B);
}

namespace {

/// A length doubles left open, met with the wide arithmetic's over the same pieces.
Enclosure widened_arc(const CertifiedCurve& curve, const std::vector<TaylorPieceOf<WideInterval>>& pieces,
                      const Enclosure& doubles) {
  const CertifiedLength l = certified_arc_length(curve, pieces, kWideArcPiecesPerSpan);
  return meet(doubles, {l.lo, l.hi});
}

/// A length a step's budget left open, met with its measure in doubles at kDeepArcPiecesPerSpan.
Enclosure deepened_arc(const CertifiedCurve& curve, double a, double b, const Enclosure& open,
                       IntervalPrecision& precision) {
  const CertifiedLength deep = deepened_arc_length(curve, a, b, {open.lo, open.hi});
  if (deep.precision == IntervalPrecision::kWide) precision = IntervalPrecision::kWide;  // a part needed it
  return {deep.lo, deep.hi};
}

}  // namespace

CertifiedStep certified_step_widened(const CertifiedCurve& curve, double a, double b,
                                     const std::array<double, 3>& position) {
  CertifiedStep out = certified_step(curve, a, b, position);
  if (!decides_length(out.arc_mm)) out.arc_mm = deepened_arc(curve, a, b, out.arc_mm, out.precision);
  const bool arc = decides_length(out.arc_mm), chord = decides_error(out.chord_mm, out.error_width_mm),
             miss = decides_error(out.eval_error_mm, out.error_width_mm);
  if (arc && chord && miss) return out;
  out.precision = IntervalPrecision::kWide;
  const IntervalRounding upward;
  const auto pieces = taylor_pieces<WideInterval>(curve, a, b);
  if (!arc) out.arc_mm = widened_arc(curve, pieces, out.arc_mm);
  const CertifiedPointOf<WideInterval> at_b = pieces.back().evaluate_at(b);
  if (!chord) {
    const CertifiedChordError c = certified_chord_error(pieces, pieces.front().evaluate_at(a).c, at_b.c);
    if (c.lo > out.chord_mm.lo) out.chord_at_u = c.at_u;  // the lower end the overlap keeps
    out.chord_mm = meet(out.chord_mm, {c.lo, c.hi});
  }
  if (!miss)
    out.eval_error_mm =
        meet(out.eval_error_mm, enclosure(norm(relative_to<WideInterval>(position, pieces.front().origin()) - at_b.c)));
  return out;
}

CertifiedSampleStep certified_sample_step_widened(const CertifiedCurve& curve, double a, double b,
                                                  const std::array<double, 3>& A, const std::array<double, 3>& B) {
  CertifiedSampleStep out = certified_sample_step(curve, a, b, A, B);
  if (!decides_length(out.arc_mm)) out.arc_mm = deepened_arc(curve, a, b, out.arc_mm, out.precision);
  const bool arc = decides_length(out.arc_mm), chord = decides_error(out.chord_mm, out.error_width_mm);
  if (arc && chord) return out;
  out.precision = IntervalPrecision::kWide;
  const IntervalRounding upward;
  const auto pieces = taylor_pieces<WideInterval>(curve, a, b);
  if (!arc) out.arc_mm = widened_arc(curve, pieces, out.arc_mm);
  if (!chord) {
    const auto& o = pieces.front().origin();
    const CertifiedChordError c =
        certified_chord_error_to_segment(pieces, relative_to<WideInterval>(A, o), relative_to<WideInterval>(B, o));
    if (c.lo > out.chord_mm.lo) out.chord_at_u = c.at_u;
    out.chord_mm = meet(out.chord_mm, {c.lo, c.hi});
  }
  return out;
}

}  // namespace nurbs_verify
