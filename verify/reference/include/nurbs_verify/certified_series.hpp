#pragma once
// Truncated Taylor series with interval coefficients: the certified tier's Taylor models.
// A Series s about X holds s[k] enclosing f^(k)(x) / k! for every x in X; the operations below
// are the standard recurrences of automatic differentiation (Griewank & Walther, ch. 13), each
// coefficient computed in interval arithmetic, so they hold for every x of X at once. Taken
// about a box U, the last coefficient is the Lagrange remainder's: f(m + t) lies in
// sum_{k<n} s_m[k] t^k + s_U[n] t^n for every m + t in U.

#include <array>
#include <cstddef>

#include "nurbs_verify/interval.hpp"

namespace nurbs_verify {

/// Coefficients a series holds: orders 0 to 9 (a curve's to 9, its speed's to 8).
inline constexpr std::size_t kSeriesTerms = 10;
template <class I>
using SeriesOf = std::array<I, kSeriesTerms>;
using Series = SeriesOf<Interval>;

template <class I = Interval>
SeriesOf<I> zero_series() {
  SeriesOf<I> s;
  s.fill(I(0.0));
  return s;
}

/// (a b)_k = sum_j a_j b_{k-j}, the first n coefficients.
template <class I>
SeriesOf<I> product(const SeriesOf<I>& a, const SeriesOf<I>& b, std::size_t n) {
  SeriesOf<I> out = zero_series<I>();
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j <= k; ++j) out[k] += a[j] * b[k - j];
  return out;
}

/// q = a / b: q_k = (a_k - sum_{j=1..k} b_j q_{k-j}) / b_0, the first n, b's terms from
/// b_terms on being 0 (a polynomial's: not multiplied). b_0 must exclude 0, else the
/// coefficients are unbounded: an answer that decides nothing, never a wrong one.
template <class I>
SeriesOf<I> quotient(const SeriesOf<I>& a, const SeriesOf<I>& b, std::size_t n, std::size_t b_terms = kSeriesTerms) {
  SeriesOf<I> q = zero_series<I>();
  for (std::size_t k = 0; k < n; ++k) {
    I r = a[k];
    for (std::size_t j = 1; j <= k && j < b_terms; ++j) r -= b[j] * q[k - j];
    q[k] = r / b[0];
  }
  return q;
}

/// r = sqrt(a): r_0 = sqrt(a_0), r_k = (a_k - sum_{j=1..k-1} r_j r_{k-j}) / (2 r_0), the first n.
template <class I>
SeriesOf<I> square_root(const SeriesOf<I>& a, std::size_t n) {
  SeriesOf<I> r = zero_series<I>();
  r[0] = sqrt(boost::numeric::max(a[0], I(0.0)));  // a square's series: never negative
  const I twice = I(2.0) * r[0];
  for (std::size_t k = 1; k < n; ++k) {
    I s = a[k];
    for (std::size_t j = 1; j < k; ++j) s -= r[j] * r[k - j];
    r[k] = s / twice;
  }
  return r;
}

/// The series of f' from f's: (f')_k = (k + 1) f_{k+1}, the first n (f's first n + 1 used).
template <class I>
SeriesOf<I> derivative(const SeriesOf<I>& f, std::size_t n) {
  SeriesOf<I> d = zero_series<I>();
  for (std::size_t k = 0; k < n; ++k) d[k] = I(static_cast<double>(k + 1)) * f[k + 1];
  return d;
}

/// A point or vector of the curve as three series (x, y, z).
template <class I>
using SeriesVec3Of = std::array<SeriesOf<I>, 3>;
using SeriesVec3 = SeriesVec3Of<Interval>;

/// a . b as a series, the first n coefficients.
template <class I>
SeriesOf<I> dot(const SeriesVec3Of<I>& a, const SeriesVec3Of<I>& b, std::size_t n) {
  SeriesOf<I> out = zero_series<I>();
  for (int c = 0; c < 3; ++c) {
    const SeriesOf<I> p = product(a[c], b[c], n);
    for (std::size_t k = 0; k < n; ++k) out[k] += p[k];
  }
  return out;
}

}  // namespace nurbs_verify
