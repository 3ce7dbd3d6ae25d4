#include "nurbs_verify/certified_trig.hpp"

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace nurbs_verify {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Terms of the Taylor polynomials: the remainder |x|^25 / 25! (sine) or |x|^24 / 24! (cosine)
/// is under 1.3e-19 for |x| <= 1.6, 3e-18 for |x| <= 2.
constexpr int kTrigTerms = 12;
/// Upper bounds of 1 / 25! and 1 / 24!.
constexpr double kInverseFactorial25 = 6.5e-26, kInverseFactorial24 = 1.7e-24;
/// Terms of the arctangent's series, z - z^3 / 3 + ...: remainder |z|^19 / 19, under 4e-19 |z|
/// for |z| <= kTaylorAtanReach.
constexpr int kAtanTerms = 9;
constexpr double kTaylorAtanReach = 0.125;

Interval power(const Interval& x, int n) {
  Interval p(1.0);
  for (int i = 0; i < n; ++i) p *= x;
  return p;
}

/// sin x at a point by Horner's nested form of its Taylor polynomial, x (1 - s/6 (1 - s/20 (...))),
/// s = x^2, plus the remainder.
Interval sin_point(double x) {
  const Interval X(x), s = X * X;
  Interval p(1.0);
  for (int k = kTrigTerms - 1; k >= 1; --k) p = Interval(1.0) - s * p / Interval(double((2 * k) * (2 * k + 1)));
  const double r = (power(Interval(std::abs(x)), 2 * kTrigTerms + 1) * Interval(kInverseFactorial25)).upper();
  return X * p + Interval(-r, r);
}

Interval cos_point(double x) {
  const Interval X(x), s = X * X;
  Interval p(1.0);
  for (int k = kTrigTerms - 1; k >= 1; --k) p = Interval(1.0) - s * p / Interval(double((2 * k - 1) * (2 * k)));
  const double r = (power(Interval(std::abs(x)), 2 * kTrigTerms) * Interval(kInverseFactorial24)).upper();
  return p + Interval(-r, r);
}

using MpfrFunction = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);

/// f(x) rounded down and up by MPFR at 53 bits (x converts exactly).
Interval mpfr_enclose(MpfrFunction f, double x) {
  MPFR_DECL_INIT(in, 53);
  MPFR_DECL_INIT(out, 53);
  mpfr_set_d(in, x, MPFR_RNDN);
  f(out, in, MPFR_RNDD);
  const double lo = mpfr_get_d(out, MPFR_RNDD);
  f(out, in, MPFR_RNDU);
  return Interval(lo, mpfr_get_d(out, MPFR_RNDU));
}

/// Whether [lo, hi] may hold a point c + 2 pi k: decided in doubles with a margin far over their
/// rounding, so that "no" is certain (a "yes" only widens the result).
bool may_hold(double lo, double hi, double c) {
  constexpr double turn = 6.283185307179586;
  const double margin = 1e-9 * (1 + std::abs(lo) + std::abs(hi));
  return std::floor((hi + margin - c) / turn) >= std::ceil((lo - margin - c) / turn);
}

/// The hull of f's values at two ends (a function with no extremum between them).
Interval hull(const Interval& a, const Interval& b) {
  return Interval(std::min(a.lower(), b.lower()), std::max(a.upper(), b.upper()));
}

double atan_bound(double z, mpfr_rnd_t mode) {
  MPFR_DECL_INIT(in, 53);
  MPFR_DECL_INIT(out, 53);
  mpfr_set_d(in, z, MPFR_RNDN);
  mpfr_atan(out, in, mode);
  return mpfr_get_d(out, mode);
}

/// atan over Z: increasing, so its ends' values; by the series near 0, else by MPFR.
Interval atan_of(const Interval& z) {
  if (std::max(-z.lower(), z.upper()) <= kTaylorAtanReach) {
    const auto at = [](double v) {
      const Interval Z(v), s = Z * Z;
      Interval p = Interval(1.0) / Interval(double(2 * kAtanTerms - 1));
      for (int k = kAtanTerms - 2; k >= 0; --k) p = Interval(1.0) / Interval(double(2 * k + 1)) - s * p;
      const double r = power(Interval(std::abs(v)), 2 * kAtanTerms + 1).upper() / (2 * kAtanTerms + 1);
      return Z * p + Interval(-r, r);
    };
    return Interval(at(z.lower()).lower(), at(z.upper()).upper());
  }
  return Interval(atan_bound(z.lower(), MPFR_RNDD), atan_bound(z.upper(), MPFR_RNDU));
}

}  // namespace

Interval sin_of(double x) { return std::abs(x) <= kTaylorSinPointReach ? sin_point(x) : mpfr_enclose(mpfr_sin, x); }

Interval pi_interval() {
  static const double lo = [] {
    MPFR_DECL_INIT(p, 53);
    mpfr_const_pi(p, MPFR_RNDD);
    return mpfr_get_d(p, MPFR_RNDD);
  }();
  static const double hi = [] {
    MPFR_DECL_INIT(p, 53);
    mpfr_const_pi(p, MPFR_RNDU);
    return mpfr_get_d(p, MPFR_RNDU);
  }();
  return Interval(lo, hi);
}

SinCos sin_cos(const Interval& x) {
  const double lo = x.lower(), hi = x.upper();
  if (!(hi - lo < 6.0)) return {Interval(-1.0, 1.0), Interval(-1.0, 1.0)};  // a turn or more (or a NaN)
  if (lo >= -kTaylorTrigReachRad && hi <= kTaylorTrigReachRad) {
    // sine increases on (-pi/2, pi/2); cosine rises to 1 at 0 and falls after.
    const Interval c_lo = cos_point(lo), c_hi = cos_point(hi);
    Interval c = hull(c_lo, c_hi);
    if (lo <= 0 && hi >= 0) c = Interval(c.lower(), 1.0);
    return {Interval(sin_point(lo).lower(), sin_point(hi).upper()), c};
  }
  constexpr double half_pi = 1.5707963267948966, pi = 3.141592653589793;
  Interval s = hull(mpfr_enclose(mpfr_sin, lo), mpfr_enclose(mpfr_sin, hi));
  Interval c = hull(mpfr_enclose(mpfr_cos, lo), mpfr_enclose(mpfr_cos, hi));
  if (may_hold(lo, hi, half_pi)) s = Interval(s.lower(), 1.0);
  if (may_hold(lo, hi, -half_pi)) s = Interval(-1.0, s.upper());
  if (may_hold(lo, hi, 0.0)) c = Interval(c.lower(), 1.0);
  if (may_hold(lo, hi, pi)) c = Interval(-1.0, c.upper());
  return {s, c};
}

Interval angle_of(const Interval& x, const Interval& y) {
  const Interval pi = pi_interval(), half_pi = pi / Interval(2.0);
  const double mx = std::abs(median(x)), my = std::abs(median(y));
  if (mx >= my) {  // across the x axis: atan(y / x), x of one sign
    if (x.lower() > 0) return atan_of(y / x);
    if (x.upper() < 0) return pi + atan_of(y / x);
  } else {  // across the y axis: pi/2 - atan(x / y), y of one sign
    if (y.lower() > 0) return half_pi - atan_of(x / y);
    if (y.upper() < 0) return -half_pi - atan_of(x / y);
  }
  return Interval(-kInf, kInf);
}

}  // namespace nurbs_verify
