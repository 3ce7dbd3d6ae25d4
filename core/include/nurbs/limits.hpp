#pragma once
// Compile-time limits. The evaluation works on stack arrays sized by the maximum degree
// (as Eigen's Spline does with a compile-time degree), so no evaluation ever allocates.

namespace nurbs {

/// Highest supported polynomial degree p. CNC programs use p <= 5 (Fanuc G06.2 allows
/// order 4, LinuxCNC G6.2 order 5 and beyond for CAM output); 9 leaves headroom.
inline constexpr int kMaxDegree = 9;

/// Highest derivative order the core evaluates (C, C', C'', C''').
inline constexpr int kMaxDerivative = 3;

}  // namespace nurbs
