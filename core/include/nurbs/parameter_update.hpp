#pragma once
// The paper's formulas, one function each. All take the derivatives at u_k and return
// plain values; the safeguards for degenerate points live in basic_interpolator.hpp.

#include <cmath>
#include <limits>

#include "nurbs/evaluate.hpp"
#include "nurbs/vec3.hpp"

namespace nurbs {

/// First-order parameter increment, du = V T / |C'(u_k)| (first term of eq. 10; eq. 7).
/// Returns 0 where |C'| = 0 (the caller's degenerate-speed rule takes over).
template <class Scalar>
Scalar taylor1_increment(const Derivatives<2, Scalar>& d, const Scalar& feed, const Scalar& period) {
  const Scalar speed = norm(d[1]);
  return speed > Scalar(0) ? feed * period / speed : Scalar(0);
}

/// Second-order parameter increment, eq. 10:
///   du = V T / |C'| - V^2 T^2 <C', C''> / (2 |C'|^4).
template <class Scalar>
Scalar taylor2_increment(const Derivatives<2, Scalar>& d, const Scalar& feed, const Scalar& period) {
  const Scalar speed2 = dot(d[1], d[1]);
  if (!(speed2 > Scalar(0))) return Scalar(0);
  using std::sqrt;
  const Scalar speed = sqrt(speed2);
  const Scalar s = feed * period;  // V T, the arc the period should cover (mm)
  return s / speed - s * s * dot(d[1], d[2]) / (Scalar(2) * speed2 * speed2);
}

/// Radius of curvature, eq. 15: rho = |C'|^3 / |C' x C''| (mm). Infinite on a straight
/// piece; 0 where |C'| = 0.
template <class Scalar>
Scalar curvature_radius(const Derivatives<2, Scalar>& d) {
  const Scalar speed = norm(d[1]);
  const Scalar bend = norm(cross(d[1], d[2]));
  if (!(bend > Scalar(0))) return speed > Scalar(0) ? std::numeric_limits<Scalar>::infinity() : Scalar(0);
  return speed * speed * speed / bend;
}

/// Critical radius of eq. 16: rho_c = V_c^2 T^2 / (8 e_max) (mm).
template <class Scalar>
Scalar critical_radius(const Scalar& commanded_feed, const Scalar& period, const Scalar& chord_tolerance) {
  return commanded_feed * commanded_feed * period * period / (Scalar(8) * chord_tolerance);
}

/// Chord-limited feed, eq. 16-17: V_c where rho >= rho_c, else V_c sqrt(rho / rho_c) (mm/s).
/// The chord-error estimate it enforces is eq. 14, e = T^2 V^2 / (8 rho) <= e_max.
template <class Scalar>
Scalar chord_limited_feed(const Scalar& rho, const Scalar& commanded_feed, const Scalar& rho_c) {
  using std::sqrt;
  if (!(rho < rho_c)) return commanded_feed;
  return commanded_feed * sqrt(rho / rho_c);
}

}  // namespace nurbs
