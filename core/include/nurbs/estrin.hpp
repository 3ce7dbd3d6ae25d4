#pragma once
// Polynomial evaluation by Estrin's scheme (Knuth, TAOCP vol. 2, 4.6.4):
//   c0 + c1 x + c2 x^2 + c3 x^3 = (c0 + c1 x) + (c2 + c3 x) x^2,
// pairs first, then pairs of pairs with x^2, x^4, ... The period's next u waits for C' at
// the new u. Horner's rule with its derivative recurrence (d' = d' x + d, d = d x + c)
// makes C' of a cubic wait for 6 dependent operations; Estrin on the coefficients of C'
// itself ((k + 1) c_{k+1}) for 3. Same accuracy class as Horner on the centred |x| <= h/2
// of a span.
//
// The batched SIMD kernel (core/src/batched_kernel.cc) repeats this operation order.

#include <array>
#include <cstddef>

#include "nurbs/inline.hpp"

namespace nurbs {

namespace detail {
constexpr int estrin_split(int n) {  // largest power of two below n (n >= 2)
  int m = 1;
  while (2 * m < n) m *= 2;
  return m;
}
constexpr int log2_of(int m) { return m > 1 ? 1 + log2_of(m / 2) : 0; }

// Terms [First, First + N) of c, with powers[j] = x^(2^j): the low half (a power of two
// of terms) plus the high half times x^m, the same tree as the level-by-level loop below.
template <int First, int N, class Scalar, std::size_t M>
NURBS_ALWAYS_INLINE Scalar estrin_tree(const std::array<Scalar, M>& c, const Scalar* powers) noexcept {
  if constexpr (N <= 0) {
    return Scalar(0);
  } else if constexpr (N == 1) {
    return c[First];
  } else {
    constexpr int m = estrin_split(N);
    return estrin_tree<First, m>(c, powers) + estrin_tree<First + m, N - m>(c, powers) * powers[log2_of(m)];
  }
}
}  // namespace detail

/// c[0] + c[1] x + ... + c[N-1] x^(N-1), N fixed at compile time (straight-line code).
template <int N, class Scalar, std::size_t M>
NURBS_ALWAYS_INLINE Scalar estrin(const std::array<Scalar, M>& c, const Scalar& x) noexcept {
  static_assert(N <= static_cast<int>(M) && N <= 16, "up to 16 terms");
  const Scalar x2 = x * x;
  const Scalar x4 = x2 * x2;
  const Scalar x8 = x4 * x4;
  const Scalar powers[4] = {x, x2, x4, x8};  // the unused ones are dropped by the compiler
  return detail::estrin_tree<0, N>(c, powers);
}

/// The same tree for a degree known only at run time: c[0] + ... + c[n-1] x^(n-1), 0 for
/// n <= 0. Overwrites c (in place: step i of a level reads 2i and 2i + 1, which no earlier
/// step of it has written).
template <class Scalar, std::size_t M>
Scalar estrin(std::array<Scalar, M>& c, int n, Scalar x) noexcept {
  if (n <= 0) return Scalar(0);
  while (n > 1) {
    const int half = n / 2;
    for (int i = 0; i < half; ++i) c[i] = c[2 * i] + c[2 * i + 1] * x;
    if (n & 1) c[half] = c[n - 1];
    n = half + (n & 1);
    x = x * x;
  }
  return c[0];
}

}  // namespace nurbs
