#pragma once
// Makes the reference's Real (cpp_bin_float_50) a CGAL number type, so that CGAL's
// Simple_cartesian kernel and squared_distance run in 50 digits. CGAL 5.5's own
// boost_mp.h covers only Boost's integer and rational types (and including it breaks
// squared_distance over cpp_bin_float_50), so the two traits are specialised here: an
// inexact field with square root, embeddable in the reals.

#include <cmath>
#include <utility>

#include <CGAL/Algebraic_structure_traits.h>
#include <CGAL/Real_embeddable_traits.h>
#include <CGAL/number_utils.h>

#include "nurbs_verify/real.hpp"

namespace CGAL {

template <>
class Algebraic_structure_traits<nurbs_verify::Real>
    : public Algebraic_structure_traits_base<nurbs_verify::Real, Field_with_sqrt_tag> {
 public:
  using Type = nurbs_verify::Real;
  using Is_exact = Tag_false;
  using Is_numerical_sensitive = Tag_true;

  struct Sqrt : public CGAL::cpp98::unary_function<Type, Type> {
    Type operator()(const Type& x) const { return boost::multiprecision::sqrt(x); }
  };
};

template <>
class Real_embeddable_traits<nurbs_verify::Real>
    : public INTERN_RET::Real_embeddable_traits_base<nurbs_verify::Real, CGAL::Tag_true> {
 public:
  using Type = nurbs_verify::Real;

  struct Abs : public CGAL::cpp98::unary_function<Type, Type> {
    Type operator()(const Type& x) const { return boost::multiprecision::abs(x); }
  };
  struct Is_finite : public CGAL::cpp98::unary_function<Type, bool> {
    bool operator()(const Type& x) const { return boost::multiprecision::isfinite(x); }
  };
  struct To_double : public CGAL::cpp98::unary_function<Type, double> {
    double operator()(const Type& x) const { return x.convert_to<double>(); }
  };
  struct To_interval : public CGAL::cpp98::unary_function<Type, std::pair<double, double>> {
    std::pair<double, double> operator()(const Type& x) const {
      // Widen by one ulp each way: the rounding of convert_to is not directed.
      const double d = x.convert_to<double>();
      return {std::nextafter(d, -HUGE_VAL), std::nextafter(d, HUGE_VAL)};
    }
  };
};

}  // namespace CGAL
