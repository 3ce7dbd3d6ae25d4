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
using Series = std::array<Interval, kSeriesTerms>;

inline Series zero_series() {
  Series s;
  s.fill(Interval(0.0));
  return s;
}

/// (a b)_k = sum_j a_j b_{k-j}, the first n coefficients.
inline Series product(const Series& a, const Series& b, std::size_t n) {
  Series out = zero_series();
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j <= k; ++j) out[k] += a[j] * b[k - j];
  return out;
}

/// q = a / b: q_k = (a_k - sum_{j=1..k} b_j q_{k-j}) / b_0, the first n, b's terms from
/// b_terms on being 0 (a polynomial's: not multiplied). b_0 must exclude 0, else the
/// coefficients are unbounded: an answer that decides nothing, never a wrong one.
inline Series quotient(const Series& a, const Series& b, std::size_t n, std::size_t b_terms = kSeriesTerms) {
  Series q = zero_series();
  for (std::size_t k = 0; k < n; ++k) {
    Interval r = a[k];
    for (std::size_t j = 1; j <= k && j < b_terms; ++j) r -= b[j] * q[k - j];
    q[k] = r / b[0];
  }
  return q;
}

/// r = sqrt(a): r_0 = sqrt(a_0), r_k = (a_k - sum_{j=1..k-1} r_j r_{k-j}) / (2 r_0), the first n.
inline Series square_root(const Series& a, std::size_t n) {
  Series r = zero_series();
  r[0] = sqrt(boost::numeric::max(a[0], Interval(0.0)));  // a square's series: never negative
  const Interval twice = Interval(2.0) * r[0];
  for (std::size_t k = 1; k < n; ++k) {
    Interval s = a[k];
    for (std::size_t j = 1; j < k; ++j) s -= r[j] * r[k - j];
    r[k] = s / twice;
  }
  return r;
}

/// The series of f' from f's: (f')_k = (k + 1) f_{k+1}, the first n (f's first n + 1 used).
inline Series derivative(const Series& f, std::size_t n) {
  Series d = zero_series();
  for (std::size_t k = 0; k < n; ++k) d[k] = Interval(static_cast<double>(k + 1)) * f[k + 1];
  return d;
}

/// A point or vector of the curve as three series (x, y, z).
using SeriesVec3 = std::array<Series, 3>;

/// a . b as a series, the first n coefficients.
inline Series dot(const SeriesVec3& a, const SeriesVec3& b, std::size_t n) {
  Series out = zero_series();
  for (int c = 0; c < 3; ++c) {
    const Series p = product(a[c], b[c], n);
    for (std::size_t k = 0; k < n; ++k) out[k] += p[k];
  }
  return out;
}

}  // namespace nurbs_verify
