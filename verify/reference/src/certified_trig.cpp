#include "nurbs_verify/certified_trig.hpp"

#include <mpfr.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace nurbs_verify {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The most terms of the sine's and the versine's polynomials: their remainders |x|^(2K+1) /
/// (2K+1)! and |x|^(2K+2) / (2K+2)! are under 3e-18 for |x| <= 2 at K = 12.
constexpr int kMaxTrigTerms = 12;
/// Fewer where |x| is smaller, each keeping the remainder under 1e-19 |x|: (reach, terms).
constexpr std::array<std::pair<double, int>, 6> kTrigTermsByReach{
    {{0.002, 3}, {0.01, 4}, {0.05, 5}, {0.3, 7}, {1.0, 10}, {2.0, 12}}};
/// A width under which an interval's polynomial is evaluated on it once (its overestimate is of
/// the width's order), not at both ends.
constexpr double kNarrowRad = 1e-9;

/// An enclosure of 1 / n for an integer n < 2^53: its ends rounded outward (the constructor of
/// the tables holds an IntervalRounding of its own).
std::pair<double, double> reciprocal(double n) {
  const Interval q = Interval(1.0) / Interval(n);
  return {q.lower(), q.upper()};
}

/// Enclosures of 1 / ((2k)(2k+1)) (the sine's), 1 / ((2k+1)(2k+2)) (the versine's), k = 1..K,
/// upper bounds of 1 / (2K+1)! and 1 / (2K+2)! for every K, the remainders' factors, and
/// 1 / (2k+1) for the arctangent's series.
struct TrigTables {
  std::array<std::pair<double, double>, kMaxTrigTerms + 1> sin_step, vers_step, atan_step;
  std::array<double, kMaxTrigTerms + 1> sin_rest, vers_rest;
  TrigTables() {
    const IntervalRounding upward;
    double factorial = 1;  // (2K+1)!, rounded: each product within an ulp, so 1.01 / it bounds 1 / the exact
    for (int k = 0; k <= kMaxTrigTerms; ++k) {
      if (k > 0) {
        sin_step[k] = reciprocal(double((2 * k) * (2 * k + 1)));
        vers_step[k] = reciprocal(double((2 * k + 1) * (2 * k + 2)));
        factorial *= double((2 * k) * (2 * k + 1));
      }
      atan_step[k] = reciprocal(double(2 * k + 1));
      sin_rest[k] = 1.01 / factorial;
      vers_rest[k] = 1.01 / (factorial * double(2 * k + 2));
    }
  }
};
const TrigTables& tables() {
  static const TrigTables t;
  return t;
}

int terms_for(double reach) {
  for (const auto& [r, k] : kTrigTermsByReach)
    if (reach <= r) return k;
  return kMaxTrigTerms;
}

Interval power(const Interval& x, int n) {
  Interval p(1.0);
  for (int i = 0; i < n; ++i) p *= x;
  return p;
}

Interval step(const std::pair<double, double>& c) { return Interval(c.first, c.second); }

/// sin x and vers x = 1 - cos x on X (|X| <= 2) by Horner's nested forms of their Taylor
/// polynomials, x (1 - s/(2 3) (1 - s/(4 5) (...))) and s/2 (1 - s/(3 4) (1 - s/(5 6) (...))),
/// s = x^2, each plus its Lagrange remainder (|sin^(n)|, |cos^(n)| <= 1). Valid for any such X.
SinCos series(const Interval& x) {
  const TrigTables& t = tables();
  const double reach = std::max(-x.lower(), x.upper());
  const int K = terms_for(reach);
  const Interval s = boost::numeric::square(x);
  Interval p(1.0), v(1.0);
  for (int k = K - 1; k >= 1; --k) {
    p = Interval(1.0) - s * p * step(t.sin_step[k]);
    v = Interval(1.0) - s * v * step(t.vers_step[k]);
  }
  const Interval R(reach);
  const double rs = (power(R, 2 * K + 1) * Interval(t.sin_rest[K])).upper();
  const double rv = (power(R, 2 * K + 2) * Interval(t.vers_rest[K])).upper();
  const Interval vers = s * v / Interval(2.0) + Interval(-rv, rv);
  return {x * p + Interval(-rs, rs), Interval(1.0) - vers, vers};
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

/// Points c_j = j / 8 and enclosures of atan(c_j) (MPFR, rounded both ways), j = 0..8: atan z =
/// atan c + atan((z - c) / (1 + z c)), the second's argument within 1/16 of 0.
constexpr int kAtanTablePoints = 8;
struct AtanTable {
  std::array<std::pair<double, double>, kAtanTablePoints + 1> at;
  AtanTable() {
    const IntervalRounding upward;
    for (int j = 0; j <= kAtanTablePoints; ++j) {
      MPFR_DECL_INIT(in, 53);
      MPFR_DECL_INIT(out, 53);
      mpfr_set_d(in, double(j) / kAtanTablePoints, MPFR_RNDN);
      mpfr_atan(out, in, MPFR_RNDD);
      at[j].first = mpfr_get_d(out, MPFR_RNDD);
      mpfr_atan(out, in, MPFR_RNDU);
      at[j].second = mpfr_get_d(out, MPFR_RNDU);
    }
  }
};
const AtanTable& atan_table() {
  static const AtanTable t;
  return t;
}

/// Terms of the arctangent's series z - z^3/3 + ... for |z| <= kAtanSeriesReach: the remainder
/// |z|^19 / 19 is under 3e-18 |z|.
constexpr int kAtanTerms = 9;
constexpr double kAtanSeriesReach = 0.125;

/// atan over Z (|Z| <= kAtanSeriesReach), by the series, Horner's form, plus its remainder (an
/// alternating series of falling terms).
Interval atan_series(const Interval& z) {
  const TrigTables& t = tables();
  const Interval s = boost::numeric::square(z);
  Interval p = step(t.atan_step[kAtanTerms - 1]);
  for (int k = kAtanTerms - 2; k >= 0; --k) p = step(t.atan_step[k]) - s * p;
  const double reach = std::max(-z.lower(), z.upper());
  const double r = power(Interval(reach), 2 * kAtanTerms + 1).upper() / (2 * kAtanTerms + 1);
  return z * p + Interval(-r, r);
}

double atan_bound(double z, mpfr_rnd_t mode) {
  MPFR_DECL_INIT(in, 53);
  MPFR_DECL_INIT(out, 53);
  mpfr_set_d(in, z, MPFR_RNDN);
  mpfr_atan(out, in, mode);
  return mpfr_get_d(out, mode);
}

/// atan at one narrow Z: the table's nearest point c, then the series on (z - c) / (1 + z c)
/// (1 + z c > 0: no branch between); by MPFR where that argument is out of the series' reach.
Interval atan_narrow(const Interval& x) {
  const double m = median(x);
  const int j = std::min(kAtanTablePoints, static_cast<int>(std::lround(std::abs(m) * kAtanTablePoints)));
  const double c = (m < 0 ? -1.0 : 1.0) * double(j) / kAtanTablePoints;
  const Interval arg = (x - Interval(c)) / (Interval(1.0) + x * Interval(c));
  if (!(std::max(-arg.lower(), arg.upper()) <= kAtanSeriesReach))
    return Interval(atan_bound(x.lower(), MPFR_RNDD), atan_bound(x.upper(), MPFR_RNDU));
  const auto& a = atan_table().at[static_cast<std::size_t>(j)];
  const Interval base = m < 0 ? Interval(-a.second, -a.first) : Interval(a.first, a.second);
  return base + atan_series(arg);
}

/// atan over Z: increasing, so from its ends unless Z is narrow.
Interval atan_of(const Interval& z) {
  if (z.upper() - z.lower() < kNarrowRad) return atan_narrow(z);
  return Interval(atan_narrow(Interval(z.lower())).lower(), atan_narrow(Interval(z.upper())).upper());
}

}  // namespace

Interval sin_of(double x) {
  return std::abs(x) <= kTaylorTrigReachRad ? series(Interval(x)).sin : mpfr_enclose(mpfr_sin, x);
}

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
  if (!(hi - lo < 6.0)) return {Interval(-1.0, 1.0), Interval(-1.0, 1.0), Interval(0.0, 2.0)};  // a turn or more
  constexpr double half_pi_lo = 1.5707963267948966, half_pi_hi = 1.5707963267948968;            // pi/2 between them
  if (lo >= -kTaylorTrigReachRad && hi <= kTaylorTrigReachRad) {
    if (hi - lo < kNarrowRad) return series(x);
    // Within (-pi, pi): the versine falls to 0 at 0 and rises after; sine rises to 1 at pi/2
    // and falls after (likewise to -1 at -pi/2).
    const SinCos a = series(Interval(lo)), b = series(Interval(hi));
    Interval vers = hull(a.vers, b.vers), sin = hull(a.sin, b.sin);
    if (lo <= 0 && hi >= 0) vers = Interval(0.0, vers.upper());
    if (lo <= half_pi_hi && hi >= half_pi_lo) sin = Interval(sin.lower(), 1.0);
    if (lo <= -half_pi_lo && hi >= -half_pi_hi) sin = Interval(-1.0, sin.upper());
    return {sin, Interval(1.0) - vers, vers};
  }
  constexpr double pi = 3.141592653589793;
  Interval s = hull(mpfr_enclose(mpfr_sin, lo), mpfr_enclose(mpfr_sin, hi));
  Interval c = hull(mpfr_enclose(mpfr_cos, lo), mpfr_enclose(mpfr_cos, hi));
  if (may_hold(lo, hi, half_pi_lo)) s = Interval(s.lower(), 1.0);
  if (may_hold(lo, hi, -half_pi_lo)) s = Interval(-1.0, s.upper());
  if (may_hold(lo, hi, 0.0)) c = Interval(c.lower(), 1.0);
  if (may_hold(lo, hi, pi)) c = Interval(-1.0, c.upper());
  return {s, c, Interval(1.0) - c};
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
