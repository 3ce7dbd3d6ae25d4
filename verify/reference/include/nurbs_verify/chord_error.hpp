#pragma once
// Exact chord error of one interpolation step: the largest distance from the curve piece
// C([a, b]) to the chord segment [C(a), C(b)] that the tool actually follows.
// Implemented in one translation unit (chord_error.cpp) that alone includes CGAL.

#include "nurbs_verify/real.hpp"
#include "nurbs_verify/reference_curve.hpp"

namespace nurbs_verify {

struct ChordError {
  Real distance;  ///< max over u in [a, b] of dist(C(u), [C(a), C(b)]), mm
  Real at_u;      ///< the parameter where it is reached
};

/// Samples per smooth piece used only to bracket the local maxima; every bracket is then
/// polished to full precision (TOMS 748). A piece of one period is far shorter than any
/// feature of the curve, so more than four maxima in one piece do not occur.
inline constexpr int kChordBracketSamples = 6;

/// The maxima of the distance are the roots of g(u) = <C(u) - Q(u), C'(u)> (Q(u) the
/// closest point of the segment) where g changes sign from + to -, plus every interior
/// knot (where C' may jump); each candidate's distance is CGAL::squared_distance over a
/// 50-digit Simple_cartesian kernel.
ChordError chord_error(const ReferenceCurve& curve, const Real& a, const Real& b);

/// As chord_error, against the segment [A, B] whose ends need not lie on the curve (two samples
/// of a recorded stream, a and b their foot parameters): the ends of [a, b] are candidates too.
ChordError chord_error_to_segment(const ReferenceCurve& curve, const Real& a, const Real& b, const RealVec3& A,
                                  const RealVec3& B);

}  // namespace nurbs_verify
