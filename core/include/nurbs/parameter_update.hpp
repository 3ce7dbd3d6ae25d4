#pragma once
// The paper's formulas, one function each. All take the derivatives at u_k and return
// plain values; the safeguards for degenerate points live in basic_interpolator.hpp.

#include <cmath>
#include <limits>

#include "nurbs/evaluate.hpp"
#include "nurbs/local_geometry.hpp"

namespace nurbs {

/// First-order parameter increment, du = V T / |C'(u_k)| (first term of eq. 10; eq. 7).
/// Returns 0 where |C'| = 0 (the caller's degenerate-speed rule takes over).
template <class Scalar>
Scalar taylor1_increment(const LocalGeometry<Scalar>& g, const Scalar& feed, const Scalar& period) {
  return feed * period * g.inv_speed;
}

/// Second-order parameter increment, eq. 10:
///   du = V T / |C'| - V^2 T^2 <C', C''> / (2 |C'|^4).
template <class Scalar>
Scalar taylor2_increment(const LocalGeometry<Scalar>& g, const Scalar& feed, const Scalar& period) {
  const Scalar s = feed * period;  // V T, the arc the period should cover (mm)
  // g.second_order is <C', C''> / (2 |C'|^4), made once per geometry (local_geometry.hpp).
  return s * g.inv_speed - s * s * g.second_order;
}

/// Radius of curvature, eq. 15: rho = |C'|^3 / |C' x C''| (mm). Infinite on a straight
/// piece; 0 where |C'| = 0.
template <class Scalar>
Scalar curvature_radius(const LocalGeometry<Scalar>& g) {
  using std::sqrt;
  if (!(g.bend > Scalar(0))) return g.speed > Scalar(0) ? std::numeric_limits<Scalar>::infinity() : Scalar(0);
  return g.speed2 * g.speed / g.bend;
}

/// Curvature, the reciprocal of eq. 15: kappa = |C' x C''| / |C'|^3 (1/mm); 0 where |C'| = 0.
template <class Scalar>
Scalar curvature(const LocalGeometry<Scalar>& g) {
  return g.speed2 > Scalar(0) ? g.bend * g.inv_speed2 * g.inv_speed : Scalar(0);
}

/// Eq. 14 solved for the feed: the V whose chord error e = (V T)^2 / (8 rho) on a circle of
/// radius rho is e_max, V = sqrt(8 e_max rho) / T (mm/s).
template <class Scalar>
Scalar chord_error_feed(const Scalar& rho, const Scalar& chord_tolerance, const Scalar& period) {
  using std::sqrt;
  return sqrt(Scalar(8) * chord_tolerance * rho) / period;
}

/// The same at curvature kappa = 1 / rho (1/mm): V = sqrt(8 e_max / kappa) / T.
template <class Scalar>
Scalar chord_error_feed_at_curvature(const Scalar& kappa, const Scalar& chord_tolerance, const Scalar& period) {
  using std::sqrt;
  return sqrt(Scalar(8) * chord_tolerance / kappa) / period;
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

/// The same from the local geometry, with rho = |C'|^3 / |C' x C''| (eq. 15) written into
/// the quotient: rho < rho_c is tested as |C'|^3 < rho_c |C' x C''| (no division for an
/// unreduced period), and a reduced period waits for one division and one root,
/// V_c sqrt(|C'|^3 / (rho_c |C' x C''|)), instead of two divisions and a root.
template <class Scalar>
Scalar chord_limited_feed(const LocalGeometry<Scalar>& g, const Scalar& commanded_feed, const Scalar& rho_c) {
  using std::sqrt;
  const Scalar speed3 = g.speed2 * g.speed;
  const Scalar limit = rho_c * g.bend;
  if (!(speed3 < limit)) return commanded_feed;
  return commanded_feed * sqrt(speed3 / limit);
}

// Convenience overloads on the derivatives themselves (tests, peers).
template <class Scalar>
Scalar taylor1_increment(const Derivatives<2, Scalar>& d, const Scalar& feed, const Scalar& period) {
  return taylor1_increment(local_geometry(d), feed, period);
}
template <class Scalar>
Scalar taylor2_increment(const Derivatives<2, Scalar>& d, const Scalar& feed, const Scalar& period) {
  return taylor2_increment(local_geometry(d), feed, period);
}
template <class Scalar>
Scalar curvature_radius(const Derivatives<2, Scalar>& d) {
  return curvature_radius(local_geometry(d));
}

}  // namespace nurbs
