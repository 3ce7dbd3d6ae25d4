#pragma once
// A validated NURBS curve (Piegl & Tiller, "The NURBS Book", eq. 4.1; the paper's eq. 1):
//   C(u) = sum_i N_{i,p}(u) w_i P_i / sum_i N_{i,p}(u) w_i,   u in [u_p, u_{m-p}].
// Built once, before motion; construction validates every rule and throws CurveError.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "nurbs/curve_error.hpp"
#include "nurbs/limits.hpp"
#include "nurbs/vec3.hpp"

namespace nurbs {

/// Homogeneous (weighted) control point Pw = (w x, w y, w z, w), P&T eq. 4.2.
template <class Scalar>
struct WeightedPoint {
  Vec3<Scalar> wp;  ///< w * P (mm * weight)
  Scalar w;         ///< weight (dimensionless, > 0)
};

template <class Scalar>
class NurbsCurve {
 public:
  /// degree: p >= 1 and <= kMaxDegree; knots: m+1 = n+p+2 values, clamped, non-decreasing;
  /// points: n+1 control points in mm (2-D curves have z = 0); weights: n+1 values > 0, or
  /// empty for all 1. Throws CurveError naming the field, index and value of the first
  /// broken rule.
  NurbsCurve(int degree, std::vector<Scalar> knots, std::vector<Vec3<Scalar>> points, std::vector<Scalar> weights = {})
      : degree_(degree), knots_(std::move(knots)), points_(std::move(points)), weights_(std::move(weights)) {
    if (weights_.empty()) weights_.assign(points_.size(), Scalar(1));
    validate();
    weighted_.reserve(points_.size());
    for (std::size_t i = 0; i < points_.size(); ++i) weighted_.push_back({points_[i] * weights_[i], weights_[i]});
  }

  /// The same curve in another scalar type (each value converted once; validated again,
  /// since rounding to float can merge knots).
  template <class Other>
  NurbsCurve<Other> cast() const {
    // A value beyond Other's range is refused as the file wrote it, not as the inf it became.
    auto fits = [](const char* field, std::size_t i, const Scalar& v) {
      using std::abs;
      if (abs(v) > Scalar(std::numeric_limits<Other>::max()))
        throw CurveError(field, i, text(v), "beyond the range of the chosen scalar type");
    };
    for (std::size_t i = 0; i < points_.size(); ++i)
      for (const Scalar& v : {points_[i].x, points_[i].y, points_[i].z}) fits("control_points", i, v);
    for (std::size_t i = 0; i < knots_.size(); ++i) fits("knots", i, knots_[i]);
    for (std::size_t i = 0; i < weights_.size(); ++i) fits("weights", i, weights_[i]);
    std::vector<Other> k(knots_.begin(), knots_.end());
    std::vector<Other> w(weights_.begin(), weights_.end());
    std::vector<Vec3<Other>> pts;
    pts.reserve(points_.size());
    for (const auto& p : points_)
      pts.emplace_back(static_cast<Other>(p.x), static_cast<Other>(p.y), static_cast<Other>(p.z));
    for (std::size_t i = 0; i < knots_.size(); ++i) k[i] = static_cast<Other>(knots_[i]);
    for (std::size_t i = 0; i < weights_.size(); ++i) w[i] = static_cast<Other>(weights_[i]);
    return NurbsCurve<Other>(degree_, std::move(k), std::move(pts), std::move(w));
  }

  int degree() const noexcept { return degree_; }
  const std::vector<Scalar>& knots() const noexcept { return knots_; }
  const std::vector<Vec3<Scalar>>& control_points() const noexcept { return points_; }
  const std::vector<Scalar>& weights() const noexcept { return weights_; }
  const std::vector<WeightedPoint<Scalar>>& weighted_points() const noexcept { return weighted_; }

  /// Index of the last control point (P&T's n).
  std::size_t n() const noexcept { return points_.size() - 1; }
  /// Start of the parameter domain, u_p.
  const Scalar& u_begin() const noexcept { return knots_[static_cast<std::size_t>(degree_)]; }
  /// End of the parameter domain, u_{m-p}.
  const Scalar& u_end() const noexcept { return knots_[knots_.size() - 1 - static_cast<std::size_t>(degree_)]; }

 private:
  /// Shortest text that reads back as the same value (0.7, not 0.69999999999999996).
  static std::string text(const Scalar& v) {
    const int lo = std::numeric_limits<Scalar>::digits10;
    const int hi = std::numeric_limits<Scalar>::max_digits10;
    std::string s;
    for (int precision = lo; precision <= hi; ++precision) {
      std::ostringstream os;
      os.precision(precision);
      os << v;
      s = os.str();
      std::istringstream back(s);
      Scalar r{};
      if (back >> r && r == v) break;
    }
    return s;
  }

  void validate() const {
    using std::isfinite;
    if (degree_ < 1 || degree_ > kMaxDegree)
      throw CurveError("degree", std::nullopt, std::to_string(degree_),
                       "degree must be between 1 and " + std::to_string(kMaxDegree));
    const auto p = static_cast<std::size_t>(degree_);
    if (points_.size() < p + 1)
      throw CurveError(
          "control_points", std::nullopt, std::to_string(points_.size()) + " points",
          "a degree-" + std::to_string(p) + " curve needs at least " + std::to_string(p + 1) + " control points");
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const auto& c = points_[i];
      if (!isfinite(c.x) || !isfinite(c.y) || !isfinite(c.z))
        throw CurveError("control_points", i, "[" + text(c.x) + ", " + text(c.y) + ", " + text(c.z) + "]",
                         "coordinates must be finite");
    }
    if (weights_.size() != points_.size())
      throw CurveError("weights", std::nullopt, std::to_string(weights_.size()) + " weights",
                       "need one weight per control point (" + std::to_string(points_.size()) + ")");
    for (std::size_t i = 0; i < weights_.size(); ++i)
      if (!isfinite(weights_[i]) || !(weights_[i] > Scalar(0)))
        throw CurveError("weights", i, text(weights_[i]), "weights must be finite and > 0");
    const auto [lightest, heaviest] = std::minmax_element(weights_.begin(), weights_.end());
    if (*heaviest > *lightest * Scalar(kMaxWeightRatio)) {
      const auto i = static_cast<std::size_t>(heaviest - weights_.begin());
      throw CurveError("weights", i, text(*heaviest),
                       "weights span more than kMaxWeightRatio = " + (std::ostringstream() << kMaxWeightRatio).str() +
                           " (lightest " + text(*lightest) +
                           "): a double cannot resolve the lighter control points beside it");
    }
    const std::size_t expected = points_.size() + p + 1;
    if (knots_.size() != expected)
      throw CurveError("knots", std::nullopt, std::to_string(knots_.size()) + " knots",
                       "need control points + degree + 1 = " + std::to_string(expected) + " knots");
    for (std::size_t i = 0; i < knots_.size(); ++i)
      if (!isfinite(knots_[i])) throw CurveError("knots", i, text(knots_[i]), "knots must be finite");
    for (std::size_t i = 1; i < knots_.size(); ++i)
      if (knots_[i] < knots_[i - 1])
        throw CurveError("knots", i, text(knots_[i]),
                         "knots must not decrease (previous knot is " + text(knots_[i - 1]) + ")");
    const std::size_t m = knots_.size() - 1;
    for (std::size_t i = 1; i <= p; ++i) {
      if (knots_[i] != knots_[0])
        throw CurveError("knots", i, text(knots_[i]),
                         "the first degree+1 = " + std::to_string(p + 1) +
                             " knots must be equal (clamped start; knot 0 is " + text(knots_[0]) + ")");
      if (knots_[m - i] != knots_[m])
        throw CurveError("knots", m - i, text(knots_[m - i]),
                         "the last degree+1 = " + std::to_string(p + 1) +
                             " knots must be equal (clamped end; last knot is " + text(knots_[m]) + ")");
    }
    if (!(knots_[p] < knots_[m - p]))
      throw CurveError("knots", p, text(knots_[p]), "empty parameter domain: first and last knots are equal");
    // Clamped means multiplicity exactly p+1 at each end: one more makes a basis function
    // vanish identically (its control point would have no effect).
    if (knots_[p + 1] == knots_[p])
      throw CurveError("knots", p + 1, text(knots_[p + 1]),
                       "the start knot is repeated more than degree+1 = " + std::to_string(p + 1) + " times");
    if (knots_[m - p - 1] == knots_[m - p])
      throw CurveError("knots", m - p - 1, text(knots_[m - p - 1]),
                       "the end knot is repeated more than degree+1 = " + std::to_string(p + 1) + " times");
    // Interior knots: multiplicity above p would break the curve (C^{-1}).
    for (std::size_t i = p + 1; i < m - p;) {
      std::size_t j = i;
      while (j + 1 < m - p && knots_[j + 1] == knots_[i]) ++j;
      const std::size_t mult = j - i + 1;
      if (mult > p)
        throw CurveError(
            "knots", i, text(knots_[i]),
            "interior knot multiplicity " + std::to_string(mult) + " exceeds the degree " + std::to_string(p));
      i = j + 1;
    }
  }

  int degree_;
  std::vector<Scalar> knots_;
  std::vector<Vec3<Scalar>> points_;
  std::vector<Scalar> weights_;
  std::vector<WeightedPoint<Scalar>> weighted_;
};

/// Whether knot span `span` (p <= span <= n) is stationary: its p+1 control points
/// coincide, so C is constant over it (repeated control points).
template <class Scalar>
bool is_stationary_span(const NurbsCurve<Scalar>& curve, std::size_t span) noexcept {
  const auto& P = curve.control_points();
  const auto p = static_cast<std::size_t>(curve.degree());
  for (std::size_t i = span - p + 1; i <= span; ++i) {
    const auto d = P[i] - P[span - p];
    if (!(d.x == Scalar(0) && d.y == Scalar(0) && d.z == Scalar(0))) return false;
  }
  return true;
}

}  // namespace nurbs
