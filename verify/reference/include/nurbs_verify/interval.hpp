#pragma once
// Intervals of doubles with outward rounding: the arithmetic of the certified tier. Every
// operation's result contains the exact result of the same operation on any points of its
// operands (Boost.Interval, rounded_arith_opp: lower ends by the negation trick under upward
// rounding), so a figure computed in it encloses the true figure. Rounding is set upward once
// per call by an IntervalRounding object, not per operation (Interval is Boost's unprotected
// type: valid only while an IntervalRounding is alive on the thread). The translation units
// that compute in it are built with -frounding-math, so that the compiler neither folds nor
// moves floating-point operations across the rounding-mode changes
// (verify/reference/CMakeLists.txt).

// Boost picks a rounding control for x86-64 (C99 fenv) and a few old targets; elsewhere (aarch64)
// it would round to nearest without a word: the C99 one there too (fesetround, glibc).
#if !defined(__x86_64__) && !defined(BOOST_NUMERIC_INTERVAL_NO_HARDWARE)
#define BOOST_NUMERIC_INTERVAL_NO_HARDWARE
#endif
#include <boost/numeric/interval.hpp>

#include <array>
#include <cfenv>
#include <cmath>

namespace nurbs_verify {

/// The C99 rounding control with each result passed through an empty asm in its register
/// instead of a volatile store and load (Boost's, against the x87's excess precision, which
/// SSE2 and AArch64 do not have): the compiler still cannot fold or merge what it cannot see,
/// and an interval operation keeps its operands in registers.
struct RegisterRoundingControl : boost::numeric::interval_lib::rounding_control<double> {
  static double force_rounding(const double& r) {
    double v = r;
#if defined(__x86_64__) && defined(__SSE2__)
    __asm__ volatile("" : "+x"(v));
#elif defined(__aarch64__)
    __asm__ volatile("" : "+w"(v));
#else
    volatile double stored = v;
    v = stored;
#endif
    return v;
  }
};

/// Boost's rounded_arith_opp with the two operations it gives two rounding-mode switches each
/// (fesetround is slow) computed under upward rounding instead:
/// sqrt rounded down is the predecessor of sqrt rounded up (the smallest double >= the root:
/// the one before it lies below), and a midpoint needs no particular rounding.
struct UpwardRounding : boost::numeric::interval_lib::rounded_arith_opp<double, RegisterRoundingControl> {
  double sqrt_down(double x) {
    const double up = sqrt_up(x);
    return up > 0 ? std::nextafter(up, 0.0) : up;
  }
  double median(double x, double y) { return x + (y - x) / 2; }
};

using ProtectedInterval = boost::numeric::interval<
    double, boost::numeric::interval_lib::policies<boost::numeric::interval_lib::save_state<UpwardRounding>,
                                                   boost::numeric::interval_lib::checking_base<double>>>;
/// The rounding mode upward for its lifetime, restored after: every public entry of the
/// certified tier holds one. One inside another (a step's arc length and chord error inside the
/// step) finds it upward already and leaves it (fesetround is slow; Boost's save_state calls it
/// twice an entry).
class IntervalRounding {
 public:
  IntervalRounding() : previous_(std::fegetround()) {
    if (previous_ != FE_UPWARD) std::fesetround(FE_UPWARD);
  }
  ~IntervalRounding() {
    if (previous_ != FE_UPWARD) std::fesetround(previous_);
  }
  IntervalRounding(const IntervalRounding&) = delete;
  IntervalRounding& operator=(const IntervalRounding&) = delete;

 private:
  int previous_;
};
using Interval = boost::numeric::interval_lib::unprotect<ProtectedInterval>::type;

/// Which arithmetic a certified figure is computed in: intervals of doubles (the fast path), or
/// of MPFR's 134-bit numbers (wide_interval.hpp: the same algorithms, for what doubles' rounding
/// leaves too wide to decide). Both round outward: either figure is proven.
enum class IntervalPrecision { kDouble, kWide };

/// An interval type's ends: double, or the wide tier's MPFR number.
template <class I>
using BoundOf = typename I::base_type;

/// A double's own bounds (the wide tier's are in wide_interval.hpp): a figure reported as a double
/// is its bound rounded outward; a probe's parameter is any nearby double.
inline double round_down(double x) { return x; }
inline double round_up(double x) { return x; }
inline double nearest_double(double x) { return x; }

/// The intersection of two enclosures of one value (both hold it: so does their overlap).
template <class I>
I meet(const I& a, const I& b) {
  const BoundOf<I> lo = a.lower() > b.lower() ? a.lower() : b.lower(),
                   hi = a.upper() < b.upper() ? a.upper() : b.upper();
  return lo <= hi ? I(lo, hi) : a;  // disjoint only through a rounding slip: keep one
}

/// Three intervals: a point or vector of the curve enclosed coordinate by coordinate, mm.
template <class I>
struct Vec3Of {
  I x, y, z;
};
using IntervalVec3 = Vec3Of<Interval>;

/// p - o enclosed: a position about the nearby origin the curve is evaluated about.
template <class I = Interval>
Vec3Of<I> relative_to(const std::array<double, 3>& p, const std::array<double, 3>& o) {
  return {I(p[0]) - I(o[0]), I(p[1]) - I(o[1]), I(p[2]) - I(o[2])};
}

template <class I>
Vec3Of<I> operator-(const Vec3Of<I>& a, const Vec3Of<I>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class I>
I dot(const Vec3Of<I>& a, const Vec3Of<I>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class I>
Vec3Of<I> cross(const Vec3Of<I>& a, const Vec3Of<I>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// |a|, enclosed (sqrt of an enclosure of a.a, clipped at 0: a square is never negative).
template <class I>
I norm(const Vec3Of<I>& a) {
  return sqrt(boost::numeric::max(
      boost::numeric::square(a.x) + boost::numeric::square(a.y) + boost::numeric::square(a.z), I(0.0)));
}

}  // namespace nurbs_verify
