#pragma once
// What the paper's update formulas need from C'(u_k) and C''(u_k): |C'|, 1/|C'|, eq. 10's
// second-order coefficient <C', C''> / (2 |C'|^4), |C' x C''|. They are computed where C'
// and C'' are (in the previous period, beside its square root), so that this period's step
// du = s / |C'| - s^2 <C', C''> / (2 |C'|^4) waits for two products, not for five. Two constructions of the same
// quantities:
// - from the Cartesian derivatives (any evaluator: A2.3, the peers, the tests);
// - from the homogeneous derivatives of a rational span polynomial, arranged so that the
//   reciprocal 1/w is not on the path from u_k to u_{k+1}. Every period waits for 1/|C'|;
//   through C' = N1 / w^2 it would wait for a division by w, then for |C'|^2, then for a
//   square root. Through |N1|^2 it waits for the square root alone, and 1/w runs beside it.

#include <cmath>

#include "nurbs/evaluate.hpp"
#include "nurbs/inline.hpp"
#include "nurbs/vec3.hpp"

namespace nurbs {

template <class Scalar>
struct LocalGeometry {
  Scalar speed2{0};        ///< |C'|^2, (mm/u)^2
  Scalar speed{0};         ///< |C'|, mm/u
  Scalar inv_speed{0};     ///< 1 / |C'|, 0 where |C'| = 0
  Scalar inv_speed2{0};    ///< 1 / |C'|^2, 0 where |C'| = 0
  Scalar second_order{0};  ///< <C', C''> / (2 |C'|^4), eq. 10's second-order coefficient, u/mm^2
  Scalar bend{0};          ///< |C' x C''|, mm^2/u^3 (its root taken here, off the path eq. 17 waits on)
};

/// From C', C'' (d[1], d[2]): one square root and one division, side by side.
template <class Scalar>
NURBS_ALWAYS_INLINE LocalGeometry<Scalar> local_geometry(const Derivatives<2, Scalar>& d) {
  using std::sqrt;
  LocalGeometry<Scalar> g;
  g.speed2 = dot(d[1], d[1]);
  // 1/|C'| as |C'| / |C'|^2: the root and the division run side by side instead of one
  // after the other, and 1/|C'|^2 serves eq. 10's second term directly.
  g.speed = sqrt(g.speed2);
  g.inv_speed2 = g.speed2 > Scalar(0) ? Scalar(1) / g.speed2 : Scalar(0);
  g.inv_speed = g.speed * g.inv_speed2;
  g.second_order = dot(d[1], d[2]) * g.inv_speed2 * g.inv_speed2 * Scalar(0.5);
  const Vec3<Scalar> b = cross(d[1], d[2]);
  g.bend = sqrt(dot(b, b));
  return g;
}

/// From the homogeneous form of P&T eq. 4.8 at one u: w, r = 1/w, N1 = w A' - w' A (so
/// C' = N1 / w^2) and N2 = w^2 A'' - 2 w' N1 - w w'' A (so C'' = N2 / w^3). With q = |N1|^2:
///   |C'|^2 = q / w^4,  |C'| = sqrt(q) / w^2,  1/|C'|^2 = w^4 / q,  1/|C'| = sqrt(q) w^2 / q,
///   <C', C''> = <N1, N2> / w^5,  |C' x C''| = |(N1 x N2) / w^5|.
template <class Scalar>
NURBS_ALWAYS_INLINE LocalGeometry<Scalar> local_geometry_homogeneous(const Scalar& w, const Scalar& r,
                                                                     const Vec3<Scalar>& n1, const Vec3<Scalar>& n2) {
  using std::sqrt;
  LocalGeometry<Scalar> g;
  const Scalar q = dot(n1, n1);
  const Scalar root = sqrt(q);
  const Scalar inv_q = q > Scalar(0) ? Scalar(1) / q : Scalar(0);
  const Scalar w2 = w * w, r2 = r * r;
  const Scalar r5 = r2 * r2 * r;
  g.speed2 = q * (r2 * r2);
  g.speed = root * r2;
  g.inv_speed2 = (w2 * w2) * inv_q;
  g.inv_speed = root * (w2 * inv_q);  // one multiply after the root: w^2 / q is ready first
  g.second_order = dot(n1, n2) * r5 * g.inv_speed2 * g.inv_speed2 * Scalar(0.5);
  const Vec3<Scalar> b = cross(n1, n2) * r5;
  g.bend = sqrt(dot(b, b));
  return g;
}

}  // namespace nurbs
