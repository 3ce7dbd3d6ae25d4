#pragma once
// Sine, cosine and the angle of a vector over intervals of doubles: the certified tier's
// trigonometry, for a helix (certified_helix.hpp). What it proves: every result contains the
// function's value at every point of the argument. Near 0 (|x| <= kTaylorTrigReachRad) by Taylor
// polynomials in interval arithmetic plus their Lagrange remainder, |x|^n / n! (|sin^(n)| <= 1),
// ends taken where the function is monotone; elsewhere, and for the arctangent of a large ratio,
// by MPFR at 53 bits with directed rounding (correctly rounded: the ends are bounds). The caller
// holds an IntervalRounding.

#include "nurbs_verify/interval.hpp"

namespace nurbs_verify {

/// Where the Taylor polynomials serve, rad: inside (-pi/2, pi/2), so sine is monotone there.
inline constexpr double kTaylorTrigReachRad = 1.5;

struct SinCos {
  Interval sin, cos;
};
/// sin and cos over X, any X (of width over 2 pi: [-1, 1]).
SinCos sin_cos(const Interval& x);
/// sin x at one x, enclosed, any x (the series to |x| <= kTaylorSinPointReach, MPFR beyond).
Interval sin_of(double x);
/// Where the sine's series serves at a point, rad: its remainder |x|^25 / 25! is under 3e-18 there.
inline constexpr double kTaylorSinPointReach = 2.0;
/// pi, enclosed.
Interval pi_interval();
/// The angle of (x, y) about the origin, enclosed, for every point of the box: a representative
/// in (-pi, 3 pi / 2), the caller chooses the turn. A box that may hold the origin, or whose
/// angles straddle the one formula's reach, gives [-inf, inf] (nothing decided).
Interval angle_of(const Interval& x, const Interval& y);

}  // namespace nurbs_verify
