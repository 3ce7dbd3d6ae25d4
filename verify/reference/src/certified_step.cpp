#include "nurbs_verify/certified_step.hpp"

#include <cmath>

#include "nurbs_verify/certified_arc_length.hpp"
#include "nurbs_verify/certified_chord.hpp"
#include "nurbs_verify/certified_model.hpp"

namespace nurbs_verify {

bool decides_error(const Enclosure& e) {
  return std::isfinite(e.lo) && std::isfinite(e.hi) && e.hi - e.lo <= kDecidedErrorWidthMm;
}

bool decides_length(const Enclosure& e) {
  return std::isfinite(e.lo) && std::isfinite(e.hi) &&
         e.hi - e.lo <= kDecidedLengthRelative * e.hi + kDecidedLengthAbsoluteMm;
}

CertifiedStep certified_step(const CertifiedCurve& curve, double a, double b, const std::array<double, 3>& position) {
  const IntervalRounding upward;
  const std::vector<TaylorPiece> pieces = taylor_pieces(curve, a, b);  // one set of series for every figure
  const CertifiedPoint at_a = pieces.front().evaluate_at(a), at_b = pieces.back().evaluate_at(b);
  CertifiedStep out;
  const CertifiedLength arc = certified_arc_length(curve, pieces);
  out.arc_mm = {arc.lo, arc.hi};
  const CertifiedChordError chord = certified_chord_error(pieces, at_a.c, at_b.c);
  out.chord_mm = {chord.lo, chord.hi};
  const Interval speed = norm(at_a.d1), bend = norm(cross(at_a.d1, at_a.d2));
  out.speed = {speed.lower(), speed.upper()};
  out.bend = {bend.lower(), bend.upper()};
  const auto& o = pieces.front().origin();
  const Interval miss = norm(relative_to(position, o) - at_b.c);
  out.eval_error_mm = {miss.lower(), miss.upper()};
  return out;
}

CertifiedSampleStep certified_sample_step(const CertifiedCurve& curve, double a, double b,
                                          const std::array<double, 3>& A, const std::array<double, 3>& B) {
  const IntervalRounding upward;
  const std::vector<TaylorPiece> pieces = taylor_pieces(curve, a, b);
  CertifiedSampleStep out;
  const CertifiedLength arc = certified_arc_length(curve, pieces);
  out.arc_mm = {arc.lo, arc.hi};
  const auto& o = pieces.front().origin();
  const CertifiedChordError chord = certified_chord_error_to_segment(pieces, relative_to(A, o), relative_to(B, o));
  out.chord_mm = {chord.lo, chord.hi};
  const CertifiedPoint at_a = pieces.front().evaluate_at(a);
  const Interval speed = norm(at_a.d1), bend = norm(cross(at_a.d1, at_a.d2));
  out.speed = {speed.lower(), speed.upper()};
  out.bend = {bend.lower(), bend.upper()};
  return out;
}

}  // namespace nurbs_verify
