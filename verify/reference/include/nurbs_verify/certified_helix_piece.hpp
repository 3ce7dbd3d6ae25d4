#pragma once
// One step of a helix in the frame of its start point H(angle_a): first axis the radius there,
// second the tangent direction of increasing angle, third the helix's normal. With phi the angle
// turned from there, r(phi) = r_a + r' phi and the normal rise n' phi (certified_helix.hpp):
//   H(phi) - H(0) = (r(phi) cos phi - r_a, r(phi) sin phi, n' phi)
//                 = (r' phi - 2 r(phi) sin^2(phi / 2), r(phi) sin phi, n' phi),
// the second form free of the cancellation of cos phi - 1. Its parameter is the fit's u over the
// step [a, b], phi = (u - a) / (b - a) dphi: a straight map, so the branch and bound of
// certified_chord.hpp runs on it as on a NURBS piece. What it proves: for every u of a box, the
// point and its first two derivatives in u lie in evaluate()'s boxes, for every r_a, r', n' and
// dphi in the enclosures it was given (certified_trig.hpp's sine and cosine).

#include <array>
#include <cstddef>

#include "nurbs_verify/certified_curve.hpp"

namespace nurbs_verify {

class HelixPiece {
 public:
  /// The step [a, b] (a < b) turning dphi (signed, rad) from radius r_a (mm), its radius
  /// growing r' mm and its normal coordinate n' mm a radian.
  HelixPiece(double a, double b, const Interval& radius, const Interval& radius_per_rad, const Interval& rise_per_rad,
             const Interval& dphi);
  double lo() const { return a_; }
  double hi() const { return b_; }
  /// Never a straight segment (certified_chord.hpp's shortcut for degree-1 pieces).
  bool straight() const { return false; }
  /// H - H(0), H' and H'' (in u) over [lo, hi] (all of them, whatever `derivatives` and
  /// `with_point` ask: their cost is the sine's). The caller holds an IntervalRounding.
  CertifiedPoint evaluate(double lo, double hi, int derivatives = 2, bool with_point = true) const;
  /// Points whose convex hull holds the piece over [lo, hi]: its box's corners.
  std::array<IntervalVec3, kCertifiedMaxDegree + 1> hull(double lo, double hi) const;
  std::size_t hull_size() const { return 8; }

 private:
  double a_, b_;
  Interval radius_, radius_per_rad_, rise_per_rad_, per_u_;  ///< per_u_: dphi / (b - a), rad/u
  struct Cached {
    double lo = 1, hi = 0;  ///< no box yet
    CertifiedPoint at;
  };
  mutable std::array<Cached, 2> cache_{};
  mutable std::size_t next_ = 0;
};

}  // namespace nurbs_verify
