#pragma once
// A helix as a program gives it (G2/G3 with a rise, rs274's ARC_FEED): its raw numbers, the
// input of both tiers' helices (closed_helix.hpp in 50 digits, certified_helix.hpp in
// intervals), which share nothing else.

#include <array>

namespace nurbs_verify {

/// A helix's raw numbers, mm and rad.
struct HelixNumbers {
  std::array<double, 3> from, to, centre;
  std::array<int, 3> axes;  ///< the plane's first axis, its second and its normal, as indices of (x, y, z)
  double sweep_rad = 0;     ///< signed (> 0 counterclockwise about the normal), with its whole turns
};

}  // namespace nurbs_verify
