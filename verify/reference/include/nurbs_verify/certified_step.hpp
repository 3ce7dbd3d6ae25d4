#pragma once
// One interpolation step measured by the certified tier: every figure an enclosure [lo, hi]
// that contains the true value (certified_arc_length.hpp, certified_chord.hpp say how each is
// proven; the point and its derivatives at u_start are de Boor's triangle in intervals,
// certified_curve.hpp).

#include <array>

#include "nurbs_verify/certified_curve.hpp"

namespace nurbs_verify {

/// An enclosure of one figure: the true value lies in [lo, hi].
struct Enclosure {
  double lo = 0, hi = 0;
};

/// The widths an enclosure must keep to decide (issue #36): an error within 1e-12 mm (or
/// kDecidedErrorResolutionUlps of its resolution, where wider), a length within 1e-12 relative
/// plus 1e-15 mm. A step measured wider goes to the wide tier, then to the fallback tier.
inline constexpr double kDecidedErrorWidthMm = 1e-12;
inline constexpr double kDecidedLengthRelative = 1e-12;
inline constexpr double kDecidedLengthAbsoluteMm = 1e-15;

struct CertifiedStep {
  Enclosure arc_mm;         ///< arc length from a to b
  Enclosure chord_mm;       ///< chord error of the step (against [C(a), C(b)])
  double chord_at_u = 0;    ///< a parameter whose distance to the chord is at least chord_mm.lo
  Enclosure eval_error_mm;  ///< |position - C(b)|
  Enclosure speed;          ///< |C'(a)|, mm/u
  Enclosure bend;           ///< |C'(a) x C''(a)|, mm^2/u^3 (curvature = bend / speed^3, the paper's eq. 15)
  IntervalPrecision precision = IntervalPrecision::kDouble;  ///< the widest arithmetic a figure needed
  double error_width_mm = kDecidedErrorWidthMm;  ///< the width its errors decide at (decided_error_width_mm)
};

/// An error need not be decided finer than this many units of the resolution a step is
/// evaluated at in doubles: an ulp of its spans' largest control-point coordinate, and |C'| times
/// an ulp of its u (a controller's positions and parameter are doubles). A 51 m line's points'
/// ulp is 7.3e-12 mm, where the double intervals' chord errors are 4.6 ulps wide
/// (CertifiedStep.AnErrorIsDecidedAtTheResolutionOfItsStep).
inline constexpr double kDecidedErrorResolutionUlps = 8;

/// max(kDecidedErrorWidthMm, kDecidedErrorResolutionUlps x the larger of an ulp of `coordinates`
/// (mm) and `speed` (mm/u) times an ulp of `u`).
double decided_error_width_mm(double coordinates, double speed, double u);

/// Whether an error's or a length's enclosure is finite and as narrow as those widths.
bool decides_error(const Enclosure& e, double width_mm = kDecidedErrorWidthMm);
bool decides_length(const Enclosure& e);

/// The overlap of two enclosures of one value (both hold it, so does their overlap).
Enclosure meet(const Enclosure& a, const Enclosure& b);

/// A recorded stream's step from sample A (foot a) to sample B (foot b), a <= b: the arc between
/// the feet and the chord error against the segment [A, B], whose ends need not lie on the curve.
struct CertifiedSampleStep {
  Enclosure arc_mm, chord_mm, speed, bend;  ///< as CertifiedStep's (speed and bend at a)
  double chord_at_u = 0;
  double error_width_mm = kDecidedErrorWidthMm;  ///< as CertifiedStep's
  IntervalPrecision precision = IntervalPrecision::kDouble;
};
CertifiedSampleStep certified_sample_step(const CertifiedCurve& curve, double a, double b,
                                          const std::array<double, 3>& A, const std::array<double, 3>& B,
                                          IntervalPrecision precision = IntervalPrecision::kDouble);

/// The step from a to b (a <= b in the domain) that commanded `position` at its end, mm, in the
/// arithmetic `precision` names (the wide one with the wide tier's budgets).
CertifiedStep certified_step(const CertifiedCurve& curve, double a, double b, const std::array<double, 3>& position,
                             IntervalPrecision precision = IntervalPrecision::kDouble);

/// The certified tier as a run uses it: certified_step in doubles, then each figure too wide to
/// decide measured again in the wide arithmetic (within its budgets) and met with the double
/// one; `precision` says whether the wide one was needed. A figure still too wide is the
/// caller's to send to the 50-digit cross-check.
CertifiedStep certified_step_widened(const CertifiedCurve& curve, double a, double b,
                                     const std::array<double, 3>& position);
/// The same for a recorded stream's step (certified_sample_step).
CertifiedSampleStep certified_sample_step_widened(const CertifiedCurve& curve, double a, double b,
                                                  const std::array<double, 3>& A, const std::array<double, 3>& B);

}  // namespace nurbs_verify
