#pragma once
// The reference's number type: 50 significant decimal digits (about 166 bits), binary
// floating point without expression templates (CGAL's kernels need plain value types).
// Against the core's double (15.9 digits) this leaves more than 30 digits of headroom, so
// the reference is provably the more precise side of every comparison.

#include <boost/multiprecision/cpp_bin_float.hpp>

namespace nurbs_verify {

using Real = boost::multiprecision::cpp_bin_float_50;

}  // namespace nurbs_verify
