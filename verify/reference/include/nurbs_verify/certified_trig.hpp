#pragma once
// Sine, cosine and the angle of a vector over intervals of doubles: the certified tier's
// trigonometry, for a helix (certified_helix.hpp). What it proves: every result contains the
// function's value at every point of the argument. Near 0 (|x| <= kTaylorTrigReachRad) by Taylor
// polynomials in interval arithmetic plus their Lagrange remainder, |x|^n / n! (|sin^(n)| <= 1),
// on a narrow argument itself, on a wider one at its ends and at the extrema it holds;
// elsewhere by MPFR at 53 bits with directed rounding (correctly rounded: the ends are bounds).
// The arctangent: atan(c) at c = j/8 by MPFR once, then atan(z) = atan(c) + atan((z - c) / (1 + z
// c)) by its alternating series. The caller holds an IntervalRounding.

#include "nurbs_verify/interval.hpp"

namespace nurbs_verify {

/// Where the Taylor polynomials serve, rad: inside (-pi, pi), where the versine is monotone on
/// each side of 0 and the sine on each side of +-pi/2; their remainders under 3e-18 there.
inline constexpr double kTaylorTrigReachRad = 2.0;

struct SinCos {
  Interval sin, cos;
  Interval vers;  ///< 1 - cos = 2 sin^2(x/2), without the cancellation near 0
};
/// sin and cos over X, any X (of width over 2 pi: [-1, 1]).
SinCos sin_cos(const Interval& x);
/// sin x at one x, enclosed, any x (the series to |x| <= kTaylorTrigReachRad, MPFR beyond).
Interval sin_of(double x);
/// pi, enclosed.
Interval pi_interval();
/// The angle of (x, y) about the origin, enclosed, for every point of the box: a representative
/// in (-pi, 3 pi / 2), the caller chooses the turn. A box that may hold the origin, or whose
/// angles straddle the one formula's reach, gives [-inf, inf] (nothing decided).
Interval angle_of(const Interval& x, const Interval& y);

}  // namespace nurbs_verify
