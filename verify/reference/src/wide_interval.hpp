#pragma once
// The certified tier's wider arithmetic: intervals of MPFR numbers at 134 bits (40 digits), each
// end rounded outward by MPFR's directed rounding (MPFR_RNDD, MPFR_RNDU: correctly rounded, so
// every result contains the exact one). Boost.Interval over Boost.Multiprecision's mpfr_float,
// the same interval type as the double tier's, so the same algorithms run in both
// (IntervalPrecision::kWide). Why MPFR, not MPFI's mpfi_float or Arb: the certified code is
// written against Boost.Interval's interface (members lower()/upper(), max, square, pow) that
// mpfi_float does not offer, MPFR is what MPFI is built on, and it is already a dependency
// (CGAL's). Numbers live on the stack (allocate_stack): an operation allocates nothing.

#include <boost/multiprecision/mpfr.hpp>

#include "nurbs_verify/interval.hpp"

namespace nurbs_verify {

using WideReal =
    boost::multiprecision::number<boost::multiprecision::mpfr_float_backend<40, boost::multiprecision::allocate_stack>,
                                  boost::multiprecision::et_off>;

/// Boost.Interval's rounding policy for WideReal: each end by MPFR's directed rounding.
struct MpfrRounding {
  using T = WideReal;
  T add_down(const T& x, const T& y) { return binary(mpfr_add, x, y, MPFR_RNDD); }
  T add_up(const T& x, const T& y) { return binary(mpfr_add, x, y, MPFR_RNDU); }
  T sub_down(const T& x, const T& y) { return binary(mpfr_sub, x, y, MPFR_RNDD); }
  T sub_up(const T& x, const T& y) { return binary(mpfr_sub, x, y, MPFR_RNDU); }
  T mul_down(const T& x, const T& y) { return binary(mpfr_mul, x, y, MPFR_RNDD); }
  T mul_up(const T& x, const T& y) { return binary(mpfr_mul, x, y, MPFR_RNDU); }
  T div_down(const T& x, const T& y) { return binary(mpfr_div, x, y, MPFR_RNDD); }
  T div_up(const T& x, const T& y) { return binary(mpfr_div, x, y, MPFR_RNDU); }
  T sqrt_down(const T& x) { return unary(mpfr_sqrt, x, MPFR_RNDD); }
  T sqrt_up(const T& x) { return unary(mpfr_sqrt, x, MPFR_RNDU); }
  T median(const T& x, const T& y) { return (x + y) / 2; }  // any point between will do
  T int_down(const T& x) { return floor(x); }
  T int_up(const T& x) { return ceil(x); }
  // Doubles and integers convert exactly at 134 bits.
  template <class U>
  T conv_down(const U& x) {
    return T(x);
  }
  template <class U>
  T conv_up(const U& x) {
    return T(x);
  }

 private:
  template <class F>
  static T binary(F f, const T& x, const T& y, mpfr_rnd_t mode) {
    T out;
    f(out.backend().data(), x.backend().data(), y.backend().data(), mode);
    return out;
  }
  template <class F>
  static T unary(F f, const T& x, mpfr_rnd_t mode) {
    T out;
    f(out.backend().data(), x.backend().data(), mode);
    return out;
  }
};

}  // namespace nurbs_verify

// Boost.Interval's sign tests compare with static_cast<T>(0): for an MPFR number that builds a zero
// (mpfr_set) on every multiplication and division; its sign is a field read (mpfr_sgn).
namespace boost::numeric::interval_lib::user {
template <>
inline bool is_zero<nurbs_verify::WideReal>(const nurbs_verify::WideReal& v) {
  return v.is_zero();  // false for a NaN, as v == 0 is
}
template <>
inline bool is_neg<nurbs_verify::WideReal>(const nurbs_verify::WideReal& v) {
  return v.sign() < 0;  // mpfr_sgn: 0 for a NaN, as v < 0 is false
}
template <>
inline bool is_pos<nurbs_verify::WideReal>(const nurbs_verify::WideReal& v) {
  return v.sign() > 0;
}
}  // namespace boost::numeric::interval_lib::user

namespace nurbs_verify {

using WideInterval = boost::numeric::interval<
    WideReal,
    boost::numeric::interval_lib::policies<MpfrRounding, boost::numeric::interval_lib::checking_base<WideReal>>>;

/// A wide bound reported as a double: rounded outward (a lower end down, an upper one up).
inline double round_down(const WideReal& x) { return mpfr_get_d(x.backend().data(), MPFR_RNDD); }
inline double round_up(const WideReal& x) { return mpfr_get_d(x.backend().data(), MPFR_RNDU); }
inline double nearest_double(const WideReal& x) { return mpfr_get_d(x.backend().data(), MPFR_RNDN); }

}  // namespace nurbs_verify
