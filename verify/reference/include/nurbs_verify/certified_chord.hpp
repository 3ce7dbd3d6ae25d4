#pragma once
// The certified chord error of one step: an enclosure [lo, hi] of max over u in [a, b] of the
// distance from C(u) to the chord segment, found by branch and bound.
// What it proves: the true maximum lies in [lo, hi]. Each parameter box U is bounded above by
// an enclosure of the distance over C(U): first-order forms of the step's Taylor models
// (certified_model.hpp), tightened by second-order forms about a point of U whose maxima are
// taken exactly; below by the distance enclosed at points of the curve (the forms' vertices). A
// box whose upper bound is under the best lower bound holds no maximum and is dropped; nothing
// is assumed about how many maxima a piece has (CertifiedChord.FindsTheHighestOfManyMaxima).
// Work is bounded: 8 evaluations a knot span of the step (its ends, two Newton steps, the
// vertex, its box and centre), then kCertifiedChordMaxBoxes, after which the enclosure is what
// was reached (its width says whether it decides).

#include <cstddef>
#include <vector>

#include "nurbs_verify/certified_curve.hpp"
#include "nurbs_verify/certified_model.hpp"

namespace nurbs_verify {

/// The width a chord error enclosure is narrowed to, mm (issue #36: at most 1e-12 mm).
inline constexpr double kCertifiedChordWidthMm = 5e-13;
/// Boxes one step's branch and bound may evaluate beyond its spans' own: a bound on its work.
inline constexpr std::size_t kCertifiedChordMaxBoxes = 4096;
/// The same in the wide arithmetic (about 30 times a box's cost), tried where doubles did not decide.
inline constexpr std::size_t kWideChordMaxBoxes = 64;

struct CertifiedChordError {
  double lo = 0, hi = 0;  ///< the chord error lies in [lo, hi], mm
  double at_u = 0;        ///< a parameter whose distance is at least lo
  std::size_t boxes = 0;  ///< parameter boxes evaluated: the work done
};

/// Against the chord [C(a), C(b)] (its ends enclosed by evaluation), a <= b in the domain, in
/// the arithmetic `precision` names.
CertifiedChordError certified_chord_error(const CertifiedCurve& curve, double a, double b,
                                          IntervalPrecision precision = IntervalPrecision::kDouble);

/// The same over a step's pieces (taylor_pieces), against the chord between their ends; or
/// between A and B, the caller's enclosures of C(a) and C(b) (about the pieces' origin).
template <class I>
CertifiedChordError certified_chord_error(const std::vector<TaylorPieceOf<I>>& pieces);
template <class I>
CertifiedChordError certified_chord_error(const std::vector<TaylorPieceOf<I>>& pieces, const Vec3Of<I>& A,
                                          const Vec3Of<I>& B);

/// Against the segment [A, B] (about the pieces' origin) over a step's pieces; its ends need not
/// lie on the curve (a recorded stream's samples).
template <class I>
CertifiedChordError certified_chord_error_to_segment(const std::vector<TaylorPieceOf<I>>& pieces, const Vec3Of<I>& A,
                                                     const Vec3Of<I>& B);

class HelixPiece;  // certified_helix_piece.hpp
/// Over one step of a helix (certified_helix.hpp), against [A, B] in the step's frame; A and B
/// the step's ends on the helix if `ends_on_curve`, else a recorded stream's samples.
CertifiedChordError certified_helix_chord_error(const HelixPiece& piece, const IntervalVec3& A, const IntervalVec3& B,
                                                bool ends_on_curve);

}  // namespace nurbs_verify
