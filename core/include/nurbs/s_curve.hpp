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
/// D(v, w) = distance, which increases with w (bisection to the resolution of the scalar).
template <class Scalar>
Scalar s_curve_reach(const Scalar& v, const Scalar& distance, const Scalar& accel, const Scalar& jerk,
                     const Scalar& cap) noexcept {
  if (!(cap > v)) return cap;
  if (s_curve(v, cap, accel, jerk).distance <= distance) return cap;
  Scalar lo = v, hi = cap;
  for (int i = 0; i < 200 && hi - lo > (hi + lo) * Scalar(1e-15); ++i) {
    const Scalar mid = (lo + hi) * Scalar(0.5);
    (s_curve(v, mid, accel, jerk).distance <= distance ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace nurbs
