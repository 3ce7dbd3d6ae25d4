#pragma once
// Knot-span search, Piegl & Tiller A2.1 (FindSpan), with a hint for the interpolator:
// u only grows from period to period, so the span of the previous period is almost
// always right, and a short forward walk replaces the binary search.

#include <cstddef>
#include <vector>

namespace nurbs {

/// The span index i with U[i] <= u < U[i+1] (P&T A2.1); u = U[n+1] maps to n, u below the
/// domain to p. NaN maps to p, so a bad u never indexes out of bounds.
template <class Scalar>
std::size_t find_span(const std::vector<Scalar>& U, int degree, const Scalar& u) noexcept {
  const std::size_t p = static_cast<std::size_t>(degree);
  const std::size_t n = U.size() - p - 2;
  if (!(u < U[n + 1])) return (u == u || u > U[n + 1]) ? n : p;  // end of domain (and NaN: p)
  if (!(u > U[p])) return p;
  std::size_t low = p, high = n + 1;  // invariant: U[low] <= u < U[high]
  while (high - low > 1) {
    const std::size_t mid = (low + high) / 2;
    if (u < U[mid])
      high = mid;
    else
      low = mid;
  }
  return low;
}

/// As find_span, walking forward from the span hint of the previous call.
template <class Scalar>
std::size_t find_span_from(const std::vector<Scalar>& U, int degree, const Scalar& u, std::size_t hint) noexcept {
  const std::size_t p = static_cast<std::size_t>(degree);
  const std::size_t n = U.size() - p - 2;
  if (hint < p || hint > n) return find_span(U, degree, u);
  for (int walk = 0; walk < 4 && hint <= n; ++walk) {
    if (u < U[hint]) break;  // behind the hint: search
    if (u < U[hint + 1]) return hint;
    if (hint == n) return n;  // u >= U[n+1]: the end of the domain
    ++hint;
  }
  return find_span(U, degree, u);
}

/// As find_span, starting from the span hint of the previous call. The test that u is
/// still in the hinted span (nearly every period) is inline; the walk is not.
template <class Scalar>
inline std::size_t find_span(const std::vector<Scalar>& U, int degree, const Scalar& u, std::size_t hint) noexcept {
  if (hint + 1 < U.size() - static_cast<std::size_t>(degree) && hint >= static_cast<std::size_t>(degree) &&
      !(u < U[hint]) && u < U[hint + 1])
    return hint;
  return find_span_from(U, degree, u, hint);
}

}  // namespace nurbs
