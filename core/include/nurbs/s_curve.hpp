#pragma once
// The jerk-limited ("S-shaped") change of feed between two feeds, with the tangential
// acceleration zero at both ends: the join of the look-ahead planner's pieces.
//
// From v0 to v1 (dv = |v1 - v0|) under |a| <= A, |j| <= J, the fastest such change is
//   dv >= A^2 / J: jerk +-J for A/J, acceleration A held for dv/A - A/J, jerk -+J for A/J;
//                  duration dv/A + A/J;
//   dv <  A^2 / J: jerk +-J for sqrt(dv/J), then -+J for as long (peak acceleration
//                  sqrt(dv J) < A); duration 2 sqrt(dv/J).
// The feed is point-symmetric about the middle, so the distance covered is the mean feed
// times the duration: D = (v0 + v1) / 2 * duration (e.g. Erkorkmaz and Altintas 2001,
// "High speed CNC system design. Part I", for the seven-phase profile it is a part of).

#include <cmath>

namespace nurbs {

template <class Scalar>
struct SCurve {
  Scalar ramp;        ///< duration of each jerk phase, s
  Scalar hold;        ///< duration of the constant-acceleration phase, s (0 when dv < A^2/J)
  Scalar peak_accel;  ///< |a| reached, mm/s^2 (<= A)
  Scalar duration;    ///< 2 ramp + hold, s
  Scalar distance;    ///< arc covered, mm
};

/// The fastest jerk-limited change of feed from v0 to v1 (mm/s, >= 0) that starts and ends
/// with zero acceleration, under |a| <= accel and |jerk| <= jerk.
template <class Scalar>
SCurve<Scalar> s_curve(const Scalar& v0, const Scalar& v1, const Scalar& accel, const Scalar& jerk) noexcept {
  using std::abs;
  using std::sqrt;
  const Scalar dv = abs(v1 - v0);
  SCurve<Scalar> c{};
  if (dv * jerk >= accel * accel) {
    c.ramp = accel / jerk;
    c.hold = dv / accel - c.ramp;
    c.peak_accel = accel;
  } else {
    c.ramp = sqrt(dv / jerk);
    c.hold = Scalar(0);
    c.peak_accel = jerk * c.ramp;
  }
  c.duration = Scalar(2) * c.ramp + c.hold;
  c.distance = (v0 + v1) * Scalar(0.5) * c.duration;
  return c;
}

/// The largest feed w >= v reachable from v (or, the profile being reversible, from which v
/// is reachable) within `distance` mm by one S-curve, capped at `cap`: the root of
/// D(v, w) = distance (D increases with w), in closed form. With x = w - v:
///   x <  A^2/J: D = (2v + x) sqrt(x/J), a cubic in y = sqrt(x): y^3 + 2v y - distance sqrt(J) = 0
///               (Cardano, one real root: y = c - 2v / (3c), c = cbrt(q/2 + sqrt(q^2/4 + (2v/3)^3)));
///   x >= A^2/J: D = (2v + x)(x/A + A/J) / 2, a quadratic in x.
template <class Scalar>
Scalar s_curve_reach(const Scalar& v, const Scalar& distance, const Scalar& accel, const Scalar& jerk,
                     const Scalar& cap) noexcept {
  using std::cbrt;
  using std::sqrt;
  if (!(cap > v)) return cap;
  if (!(distance > Scalar(0))) return v;
  if (s_curve(v, cap, accel, jerk).distance <= distance) return cap;
  const Scalar knee = accel * accel / jerk;  // dv where the acceleration bound starts to hold
  Scalar x;
  if (s_curve(v, v + knee, accel, jerk).distance >= distance) {
    const Scalar p3 = Scalar(2) * v / Scalar(3), q = distance * sqrt(jerk);
    const Scalar c = cbrt(q * Scalar(0.5) + sqrt(q * q * Scalar(0.25) + p3 * p3 * p3));
    Scalar y = c > Scalar(0) ? c - p3 / c : Scalar(0);
    // c - p3 / c cancels where the distance is small against v: polish on the cubic.
    for (int k = 0; k < 3; ++k) y -= (y * y * y + Scalar(2) * v * y - q) / (Scalar(3) * y * y + Scalar(2) * v);
    x = y * y;
  } else {
    // x^2 / A + x (A/J + 2v/A) + 2 v A/J - 2 distance = 0
    const Scalar a2 = Scalar(1) / accel, b = accel / jerk + Scalar(2) * v / accel;
    const Scalar c0 = Scalar(2) * v * accel / jerk - Scalar(2) * distance;
    x = (-b + sqrt(b * b - Scalar(4) * a2 * c0)) / (Scalar(2) * a2);
  }
  if (!(x > Scalar(0))) return v;
  // Rounding may leave the root a few ulps past the distance: never report more than fits
  // (shrink x by 1e-15, 4e-15, ...: at most ~25 rounds to any relative error).
  Scalar w = v + x;
  for (Scalar shrink = Scalar(1e-15); w > v && s_curve(v, w, accel, jerk).distance > distance && shrink < Scalar(1);
       shrink *= Scalar(4))
    w = v + x * (Scalar(1) - shrink);
  if (s_curve(v, w, accel, jerk).distance > distance) w = v;
  return w < cap ? w : cap;
}

}  // namespace nurbs
