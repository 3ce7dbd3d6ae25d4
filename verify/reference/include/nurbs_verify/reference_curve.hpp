#pragma once
// The independent reference evaluator. It shares no evaluation code with core/: where the
// core multiplies basis-function derivatives (P&T A2.3) into homogeneous points and applies
// the quotient rule A4.2, this builds the control nets of the derivative curves of the
// homogeneous B-spline once (P&T eq. 3.8, A3.3), evaluates each net by de Boor's
// triangle (P&T eq. 3.11 / de Boor 1972) in 50-digit arithmetic, and applies the quotient
// rule in its own closed form. Its inputs are the file's raw numbers (doubles, converted
// exactly), never a core object; this library includes no header of core/. A helix's move,
// which no NURBS is, is its closed form (closed_helix.hpp) over its fit's parameter.

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "nurbs_verify/closed_helix.hpp"
#include "nurbs_verify/real.hpp"

namespace nurbs_verify {

/// A point or vector in 50-digit arithmetic.
struct RealVec3 {
  Real x, y, z;
};

/// C, C', C'' at one parameter (mm, mm/u, mm/u^2).
struct RealDerivatives {
  RealVec3 c, d1, d2;
};

/// |C'| (mm/u) and |C' x C''| (mm^2/u^3) of one evaluation: curvature = bend / speed^3
/// (the paper's eq. 15 inverted).
struct SpeedAndBend {
  Real speed, bend;
};
SpeedAndBend speed_and_bend(const RealDerivatives& d);

class ReferenceCurve {
 public:
  /// Built from a curve file's numbers (degree, knots, control points in mm, weights);
  /// the data must already be valid (the loader checked them), this class only evaluates.
  ReferenceCurve(int degree, const std::vector<double>& knots, const std::vector<std::array<double, 3>>& points,
                 const std::vector<double>& weights);
  /// A helix in closed form (closed_helix.hpp), its parameter that of the fit given as the NURBS.
  ReferenceCurve(int degree, const std::vector<double>& knots, const std::vector<std::array<double, 3>>& points,
                 const std::vector<double>& weights, const HelixNumbers& helix);

  /// C(u) by de Boor on the homogeneous control points.
  RealVec3 point(const Real& u) const;
  /// C(u) and C'(u).
  void point_and_tangent(const Real& u, RealVec3& c, RealVec3& d1) const;
  /// C(u), C'(u), C''(u).
  RealDerivatives derivatives(const Real& u) const;

  const Real& u_begin() const { return knots_[degree_]; }
  const Real& u_end() const { return knots_[knots_.size() - 1 - degree_]; }
  /// Distinct knot values inside the domain, both ends included (breakpoints).
  const std::vector<Real>& breakpoints() const { return breakpoints_; }
  /// Multiplicity of each breakpoint (parallel to breakpoints()).
  const std::vector<int>& breakpoint_multiplicity() const { return multiplicity_; }
  std::size_t degree() const { return degree_; }
  /// Whether its points are a helix's closed form rather than its NURBS's.
  bool is_closed_helix() const { return helix_.has_value(); }
  /// A closed helix's length from u = a to b (a <= b), mm, in closed form (ClosedHelix::length).
  Real helix_length(const Real& a, const Real& b) const;

  /// The whole curve's length as curve_length() last computed it (length, error estimate,
  /// pieces), kept so that many runs on one curve compute it once; set from one thread.
  struct WholeLength {
    Real length, error_estimate;
    long pieces;
  };
  const std::optional<WholeLength>& whole_length() const { return whole_length_; }
  void remember_whole_length(const WholeLength& w) const { whole_length_ = w; }

 private:
  using Homogeneous = std::array<Real, 4>;  // (w x, w y, w z, w)
  /// Span s with U[s] <= u < U[s+1], s in [p, n] (its own search, std::upper_bound).
  std::size_t span_of(const Real& u) const;
  /// de Boor's triangle on the k-th derivative net (degree p-k) in span s.
  Homogeneous de_boor(std::size_t k, std::size_t s, const Real& u) const;

  std::size_t degree_;
  std::vector<Real> knots_;
  std::vector<std::vector<Homogeneous>> nets_;  // nets_[k]: control points of Cw^(k)
  std::vector<Real> breakpoints_;
  std::vector<int> multiplicity_;
  mutable std::optional<WholeLength> whole_length_;
  std::optional<ClosedHelix> helix_;
  /// The fit's evaluation at u moved onto the helix (order: derivatives wanted), if there is one.
  void onto_helix(RealDerivatives& d, const Real& u, int order) const;
  /// u's fraction of the domain: near the fit's fraction of the helix's sweep.
  Real fraction_of(const Real& u) const { return (u - u_begin()) / (u_end() - u_begin()); }
};

}  // namespace nurbs_verify
