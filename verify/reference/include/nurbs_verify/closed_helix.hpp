#pragma once
// A helix (G2/G3 with a rise, rs274's ARC_FEED) in closed form, which no NURBS is: the
// reference's curve of a helical move. Its points lie on the helix itself; its parameter is its
// NURBS fit's, through the angle of the fit's point about the helix's axis, so a variant's u
// (which runs the fit) means the same place on both. Angle, radius and rise are linear in the
// fraction of the sweep (a radius that ends otherwise than it starts spirals, as LinuxCNC's
// arcs do), so the helix starts and ends exactly where the program says.

#include <array>

#include "nurbs_verify/helix_numbers.hpp"
#include "nurbs_verify/real.hpp"

namespace nurbs_verify {

struct RealVec3;
struct RealDerivatives;

class ClosedHelix {
 public:
  explicit ClosedHelix(const HelixNumbers& numbers);

  /// The helix's point at the angle of the fit's point `fit.c`, and (order 1, 2) its derivatives
  /// in the fit's parameter by the chain rule through that angle. `fraction` is near the fit's
  /// fraction of its sweep (within a quarter turn), which says which turn the angle is on.
  void at_angle_of(RealDerivatives& fit, const Real& fraction, int order) const;
  /// The helix's length between the angles of two of the fit's points, in closed form, mm.
  Real length(const RealVec3& fit_a, const Real& fraction_a, const RealVec3& fit_b, const Real& fraction_b) const;

 private:
  /// A fit point's angle about the axis (on the turn `fraction` says), its cosine, sine and distance.
  struct Angle {
    Real angle, cos, sin, rho;
  };
  Angle angle_of(const RealVec3& fit, const Real& fraction) const;

  std::array<int, 3> axes_;
  Real centre_a_, centre_b_;
  Real start_angle_, sweep_;
  Real start_radius_, radius_rise_;  ///< radius = start_radius_ + radius_rise_ * fraction
  Real start_normal_, rise_;         ///< normal coordinate = start_normal_ + rise_ * fraction
};

}  // namespace nurbs_verify
