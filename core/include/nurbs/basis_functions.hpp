#pragma once
// Non-zero B-spline basis functions and their derivatives, Piegl & Tiller A2.3
// (DersBasisFuns), on fixed-size stack arrays: no allocation per call.

#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "nurbs/limits.hpp"

namespace nurbs {

/// ders[k][j] = d^k/du^k N_{span-p+j, p}(u), for k = 0..Order and j = 0..p (P&T eq. 2.9, A2.3).
template <int Order, class Scalar>
using BasisDerivatives = std::array<std::array<Scalar, kMaxDegree + 1>, Order + 1>;

template <int Order, class Scalar>
void basis_derivatives(const std::vector<Scalar>& U, int degree, std::size_t span, const Scalar& u,
                       BasisDerivatives<Order, Scalar>& ders) noexcept {
  static_assert(Order >= 0 && Order <= kMaxDegree);
  const int p = degree;
  std::array<std::array<Scalar, kMaxDegree + 1>, kMaxDegree + 1> ndu;  // P&T: ndu[j][r]
  std::array<Scalar, kMaxDegree + 1> left, right;
  ndu[0][0] = Scalar(1);
  for (int j = 1; j <= p; ++j) {  // triangular table of basis functions and knot differences
    left[j] = u - U[span + 1 - j];
    right[j] = U[span + j] - u;
    Scalar saved(0);
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];  // lower triangle: knot differences
      const Scalar temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;  // upper triangle: basis functions, eq. 2.5
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j) ders[0][j] = ndu[j][p];
  // A2.3 holds for derivative orders up to p; higher ones of a degree-p piece are zero.
  const int order = std::min(Order, p);
  for (int k = order + 1; k <= Order; ++k)
    for (int j = 0; j <= p; ++j) ders[k][j] = Scalar(0);
  // Derivatives by eq. 2.9, alternating between the two rows of a.
  std::array<std::array<Scalar, kMaxDegree + 1>, 2> a;
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = Scalar(1);
    for (int k = 1; k <= order; ++k) {
      Scalar d(0);
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = (rk >= -1) ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      ders[k][r] = d;
      std::swap(s1, s2);
    }
  }
  // Multiply by p!/(p-k)!.
  Scalar factor(p);
  for (int k = 1; k <= order; ++k) {
    for (int j = 0; j <= p; ++j) ders[k][j] *= factor;
    factor *= Scalar(p - k);
  }
}

}  // namespace nurbs
