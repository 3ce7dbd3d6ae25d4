#include "nurbs_verify/closed_helix.hpp"

#include <boost/math/constants/constants.hpp>
#include <cmath>

#include "nurbs_verify/reference_curve.hpp"

namespace nurbs_verify {
namespace {

Real& coordinate(RealVec3& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; }
const Real& coordinate(const RealVec3& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; }

}  // namespace

ClosedHelix::ClosedHelix(const HelixNumbers& n) : axes_(n.axes) {
  const auto a = static_cast<std::size_t>(axes_[0]), b = static_cast<std::size_t>(axes_[1]),
             normal = static_cast<std::size_t>(axes_[2]);
  centre_a_ = n.centre[a];
  centre_b_ = n.centre[b];
  const Real fa = Real(n.from[a]) - centre_a_, fb = Real(n.from[b]) - centre_b_;
  const Real ta = Real(n.to[a]) - centre_a_, tb = Real(n.to[b]) - centre_b_;
  start_angle_ = atan2(fb, fa);
  // The sweep in 50 digits: the ends' angles apart, plus the whole turns the program's sweep has.
  const Real turn = 2 * boost::math::constants::pi<Real>();
  const Real between = atan2(tb, ta) - start_angle_;
  sweep_ = between + turn * round((Real(n.sweep_rad) - between) / turn);
  start_radius_ = sqrt(fa * fa + fb * fb);
  radius_rise_ = sqrt(ta * ta + tb * tb) - start_radius_;
  start_normal_ = n.from[normal];
  rise_ = Real(n.to[normal]) - start_normal_;
}

ClosedHelix::Angle ClosedHelix::angle_of(const RealVec3& fit, const Real& fraction) const {
  Angle out;
  const Real x = coordinate(fit, axes_[0]) - centre_a_, y = coordinate(fit, axes_[1]) - centre_b_;
  out.rho = sqrt(x * x + y * y);
  out.cos = x / out.rho;
  out.sin = y / out.rho;
  // A double's angle a0, then a += asin(s) = s + s^3 / 6 with s = sin(a - a0) (|s| < 1e-15: the
  // next term is below 1e-74): a third of the cost of a 50-digit atan2, most of a point's.
  const double a0 = std::atan2(y.convert_to<double>(), x.convert_to<double>());
  const Real s = cos(Real(a0)) * out.sin - sin(Real(a0)) * out.cos;
  out.angle = Real(a0) + s + s * s * s / 6;
  const Real turn = 2 * boost::math::constants::pi<Real>();
  out.angle += turn * round((start_angle_ + sweep_ * fraction - out.angle) / turn);  // on the turn `fraction` says
  return out;
}

Real ClosedHelix::length(const RealVec3& fit_a, const Real& fraction_a, const RealVec3& fit_b,
                         const Real& fraction_b) const {
  // |H'(angle)|^2 = r^2 + c^2 with r = r0 + r' (angle - a0) and c^2 = r'^2 + n'^2, so with t = r:
  //   length = (F(t_b) - F(t_a)) / r',  F(t) = (t s + c^2 asinh(t / c)) / 2,  s = sqrt(t^2 + c^2),
  // here rearranged so that nothing cancels as r' -> 0 (then it is sqrt(r^2 + n'^2) |angle_b - angle_a|):
  //   t_b s_b - t_a s_a = dt ((s_a + s_b) / 2 + (t_a + t_b)^2 / (2 (s_a + s_b))),
  //   asinh(t_b / c) - asinh(t_a / c) = asinh(dt X),  X = (t_a + t_b) / (t_b s_a + t_a s_b).
  const Real angle_a = angle_of(fit_a, fraction_a).angle, da = angle_of(fit_b, fraction_b).angle - angle_a;
  const Real dr = radius_rise_ / sweep_, dn = rise_ / sweep_, c2 = dr * dr + dn * dn;
  const Real fa = (angle_a - start_angle_) / sweep_;
  const Real ta = start_radius_ + radius_rise_ * fa, tb = ta + dr * da;
  const Real sa = sqrt(ta * ta + c2), sb = sqrt(tb * tb + c2);
  const Real X = (ta + tb) / (tb * sa + ta * sb), z = dr * da * X;
  const Real asinh_over_z = z == 0 ? Real(1) : asinh(z) / z;
  return abs(da) / 2 * ((sa + sb) / 2 + (ta + tb) * (ta + tb) / (2 * (sa + sb)) + c2 * X * asinh_over_z);
}

void ClosedHelix::at_angle_of(RealDerivatives& fit, const Real& fraction, int order) const {
  const int a = axes_[0], b = axes_[1], normal = axes_[2];
  const Real x = coordinate(fit.c, a) - centre_a_, y = coordinate(fit.c, b) - centre_b_;
  const Angle at = angle_of(fit.c, fraction);
  const Real &cos_t = at.cos, &sin_t = at.sin, &rho = at.rho;
  const Real f = (at.angle - start_angle_) / sweep_;
  const Real r = start_radius_ + radius_rise_ * f;
  RealDerivatives h;
  coordinate(h.c, a) = centre_a_ + r * cos_t;
  coordinate(h.c, b) = centre_b_ + r * sin_t;
  coordinate(h.c, normal) = start_normal_ + rise_ * f;
  if (order >= 1) {
    // d/d(angle) of the closed form, then the chain rule through the fit's angle:
    //   angle' = (x y' - y x') / rho^2,
    //   angle'' = (x y'' - y x'') / rho^2 - 2 (x y' - y x') (x x' + y y') / rho^4.
    const Real dr = radius_rise_ / sweep_, dn = rise_ / sweep_;
    const Real dx = coordinate(fit.d1, a), dy = coordinate(fit.d1, b);
    const Real rho2 = rho * rho, cross = x * dy - y * dx;
    const Real da = cross / rho2;
    const Real ha = dr * cos_t - r * sin_t, hb = dr * sin_t + r * cos_t;
    coordinate(h.d1, a) = ha * da;
    coordinate(h.d1, b) = hb * da;
    coordinate(h.d1, normal) = dn * da;
    if (order >= 2) {
      const Real ddx = coordinate(fit.d2, a), ddy = coordinate(fit.d2, b);
      const Real dda = (x * ddy - y * ddx) / rho2 - 2 * cross * (x * dx + y * dy) / (rho2 * rho2);
      const Real haa = -2 * dr * sin_t - r * cos_t, hbb = 2 * dr * cos_t - r * sin_t;
      coordinate(h.d2, a) = haa * da * da + ha * dda;
      coordinate(h.d2, b) = hbb * da * da + hb * dda;
      coordinate(h.d2, normal) = dn * dda;
    }
  }
  fit = h;
}

}  // namespace nurbs_verify
