#pragma once
// The curves every interpolator battery runs over (STYLE.md habit 3): a straight line, a
// near-cusp, repeated knots, a rational conic, a random curve, and the degenerate ones.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "nurbs/nurbs_curve.hpp"

namespace fixtures {

template <class S>
using Curve = nurbs::NurbsCurve<S>;
template <class S>
using V = nurbs::Vec3<S>;

/// Straight 3-D segment of length 130 mm, degree 1.
template <class S>
Curve<S> line() {
  return Curve<S>(1, {S(0), S(0), S(1), S(1)}, {V<S>(S(0), S(0), S(0)), V<S>(S(30), S(40), S(120))});
}

/// Quarter circle radius 10 mm, rational quadratic (weight sqrt(2)/2).
template <class S>
Curve<S> quarter_circle() {
  using std::sqrt;
  return Curve<S>(2, {S(0), S(0), S(0), S(1), S(1), S(1)},
                  {V<S>(S(10), S(0), S(0)), V<S>(S(10), S(10), S(0)), V<S>(S(0), S(10), S(0))},
                  {S(1), sqrt(S(2)) / S(2), S(1)});
}

/// Cubic whose polygon nearly folds back: a sharp but regular turn (rho ~ 0.01 mm).
template <class S>
Curve<S> near_cusp() {
  return Curve<S>(
      3, {S(0), S(0), S(0), S(0), S(1), S(1), S(1), S(1)},
      {V<S>(S(0), S(0), S(0)), V<S>(S(10), S(10), S(0)), V<S>(S(10.01), S(10), S(0)), V<S>(S(0), S(20), S(0))});
}

/// Cubic with a true cusp: two equal middle control points make C' vanish at u = 0.5.
template <class S>
Curve<S> cusp() {
  return Curve<S>(3, {S(0), S(0), S(0), S(0), S(1), S(1), S(1), S(1)},
                  {V<S>(S(0), S(0), S(0)), V<S>(S(10), S(10), S(0)), V<S>(S(0), S(10), S(0)), V<S>(S(10), S(0), S(0))});
}

/// Cubic with a double interior knot (C1) and a triple one (C0, a corner).
template <class S>
Curve<S> repeated_knots() {
  return Curve<S>(3, {S(0), S(0), S(0), S(0), S(0.3), S(0.3), S(0.6), S(0.6), S(0.6), S(1), S(1), S(1), S(1)},
                  {V<S>(S(0), S(0), S(0)), V<S>(S(5), S(8), S(0)), V<S>(S(10), S(9), S(1)), V<S>(S(15), S(4), S(2)),
                   V<S>(S(20), S(0), S(2)), V<S>(S(25), S(6), S(0)), V<S>(S(30), S(12), S(0)), V<S>(S(35), S(3), S(1)),
                   V<S>(S(40), S(0), S(0))});
}

/// Cubic whose four middle control points coincide: the curve stands still over a span.
template <class S>
Curve<S> stationary_span() {
  return Curve<S>(3, {S(0), S(0), S(0), S(0), S(0.25), S(0.5), S(0.75), S(1), S(1), S(1), S(1)},
                  {V<S>(S(0), S(0), S(0)), V<S>(S(5), S(5), S(0)), V<S>(S(5), S(5), S(0)), V<S>(S(5), S(5), S(0)),
                   V<S>(S(5), S(5), S(0)), V<S>(S(10), S(0), S(0)), V<S>(S(15), S(5), S(0))});
}

/// A seeded random 3-D rational curve: degree 2..5, 12 control points in a 50 mm box.
template <class S>
Curve<S> random_curve(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-25.0, 25.0), weight(0.5, 2.0), gap(0.2, 1.0);
  const int p = 2 + static_cast<int>(seed % 4);
  const int n_points = 12;
  std::vector<S> knots(static_cast<std::size_t>(p + 1), S(0));
  double k = 0;
  for (int i = 0; i < n_points - p - 1; ++i) knots.push_back(S(k += gap(rng)));
  k += gap(rng);
  for (auto& x : knots) x = x / S(k);
  for (int i = 0; i <= p; ++i) knots.push_back(S(1));
  std::vector<V<S>> pts;
  std::vector<S> w;
  for (int i = 0; i < n_points; ++i) {
    pts.emplace_back(S(coord(rng)), S(coord(rng)), S(coord(rng)));
    w.push_back(S(weight(rng)));
  }
  return Curve<S>(p, knots, pts, w);
}

}  // namespace fixtures
