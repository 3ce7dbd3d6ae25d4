#pragma once
// The certified tier's helix: the closed form closed_helix.hpp defines (G2/G3 with a rise, or a spiral),
// over its NURBS fit's parameter through the angle of the fit's point about the helix's axis,
// enclosed in intervals of doubles. It shares no code with closed_helix.cpp, its 50-digit
// cross-check. What it proves, for a step [a, b] of the fit's parameter:
// - the angles: of C_fit(a) and C_fit(b) (certified_curve.hpp's enclosures) by
//   certified_trig.hpp's angle_of; the step's own angle from the cross and dot products of the
//   two, so that it keeps its relative precision however far the helix is from the origin;
// - the length, between the two angles: |H'(phi)| = sqrt(r(phi)^2 + r'^2 + n'^2) is convex in
//   phi (the norm of an affine map), so the midpoint rule bounds it below and the trapezoid rule
//   above, on parts of the step until they decide;
// - the chord error: certified_chord.hpp's branch and bound over the arc in its start's frame
//   (certified_helix_piece.hpp). The arc between the angles is the set the step's points span
//   only where the fit's angle moves one way over the step: a step where that is not proven
//   (C_fit x C_fit' of one sign) is left undecided, for the 50-digit tier.
// A position's closest point (a recorded stream's foot) is a branch and bound over the fraction f
// of the sweep: with q at distance rho from the axis and angle psi, and beta = angle(f) - psi,
//   |H(f) - q|^2 = (r - rho)^2 + 4 r rho sin^2(beta / 2) + (n - n_q)^2,
// bounded below on a box by that natural extension and by its second-order form about a point of
// the box, minimised exactly; above by points' distances (as certified_foot.hpp does on a NURBS).

#include <array>
#include <vector>

#include "nurbs_verify/certified_curve.hpp"
#include "nurbs_verify/certified_foot.hpp"
#include "nurbs_verify/certified_step.hpp"
#include "nurbs_verify/helix_numbers.hpp"

namespace nurbs_verify {

class CertifiedHelix {
 public:
  /// The helix `numbers`, over its NURBS fit `fit` (whose points lie near the helix).
  CertifiedHelix(const HelixNumbers& numbers, CertifiedCurve fit);

  /// The step from a to b (a <= b in the domain) that commanded `position` at its end (certified_step.hpp).
  CertifiedStep step(double a, double b, const std::array<double, 3>& position) const;
  /// A recorded stream's step from sample A (foot a) to sample B (foot b), a <= b.
  CertifiedSampleStep sample_step(double a, double b, const std::array<double, 3>& A,
                                  const std::array<double, 3>& B) const;
  /// q's closest point, then one per other place the helix passes q within tie_mm of it (the turns
  /// of a flat spiral), each at the fit's parameter of its angle (CertifiedFootFinder::closest_ties).
  /// None where q lies on the axis (every angle as close) or the work bound was reached undecided.
  std::vector<CertifiedFoot> closest_ties(const std::array<double, 3>& q, double tie_mm) const;
  /// The length of the whole helix, mm.
  Enclosure length() const;
  const CertifiedCurve& fit() const { return fit_; }

 private:
  struct Frame;
  Frame frame(double a, double b) const;
  Interval angle_on_turn(const Interval& representative, double u) const;
  /// The fit's parameter whose point's angle is the helix's at fraction f (Newton in doubles).
  double u_at_fraction(double f) const;

  CertifiedCurve fit_;
  std::array<int, 3> axes_;
  std::array<double, 3> centre_;
  Interval start_angle_, sweep_;              ///< rad
  Interval start_radius_, radius_rise_;       ///< mm: radius = start + rise * fraction of the sweep
  Interval start_normal_, normal_rise_;       ///< mm: the normal coordinate likewise
  Interval radius_per_rad_, normal_per_rad_;  ///< the rises a radian, mm/rad
  double start_angle_mid_ = 0, sweep_mid_ = 0;
};

}  // namespace nurbs_verify
