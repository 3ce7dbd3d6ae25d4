#pragma once
// Compile-time limits. The evaluation works on stack arrays sized by the maximum degree
// (as Eigen's Spline does with a compile-time degree), so no evaluation ever allocates.

namespace nurbs {

/// Highest supported polynomial degree p. CNC programs use p <= 5 (Fanuc G06.2 allows
/// order 4, LinuxCNC G6.2 order 5 and beyond for CAM output); 9 leaves headroom.
inline constexpr int kMaxDegree = 9;

/// Highest derivative order the core evaluates (C, C', C'', C''').
inline constexpr int kMaxDerivative = 3;

/// Longest arc a period may cover by its upper bound (arc_bound.hpp), in units of its V_k T
/// (dimensionless; ordinary periods cover 1 V_k T, and nurbs-verify fails any period over 3).
inline constexpr double kMaxPeriodArcFactor = 2;

/// Most halvings of one step while bounding its arc (each halves du: far below a ulp of u).
inline constexpr int kMaxStepHalvings = 128;

/// Largest ratio of a curve's heaviest weight to its lightest (dimensionless): near 1 / epsilon
/// (4.5e15) the light points vanish in the rounding of sum N_i w_i
/// (Cli.WeightsBeyondWhatADoubleResolvesAreRefused).
inline constexpr double kMaxWeightRatio = 1e14;

/// Smallest chord tolerance e_max, mm (1 nm, the finest linear scales' resolution): eq. 17's feed
/// goes as sqrt(e_max), so the periods grow without bound below it
/// (Cli.AChordToleranceBelowAnyMachinesResolutionIsRefused).
inline constexpr double kMinChordToleranceMm = 1e-6;

}  // namespace nurbs
