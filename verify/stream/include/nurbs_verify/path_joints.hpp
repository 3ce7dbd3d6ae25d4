#pragma once
// How a program's moves meet: joined ends, the turn between their tangents, and the blend
// tolerance and reach LinuxCNC's planner takes at a corner (tc.c, blendmath.c).

#include <array>
#include <optional>
#include <vector>

#include "nurbs_io/toolpath.hpp"

namespace nurbs_verify {

/// Moves whose ends lie this close are joined, mm (a program's numbers, not a gap).
inline constexpr double kJoinedEndsMm = 1e-9;
/// Two moves meet at a corner where their tangents turn by more than this, rad (below it a
/// junction is tangent: a line into its tangent arc).
inline constexpr double kCornerMinTurnRad = 1e-3;

/// Whether move b starts where move a ends.
bool joined(const nurbs_io::LoadedCurve& a, const nurbs_io::LoadedCurve& b);
/// A clamped move's tangent direction at its end (or start): along its last (first) two
/// distinct control points (P&T eq. 4.9), not normalised.
std::array<double, 3> move_tangent(const nurbs_io::LoadedCurve& m, bool at_end);
/// The corner's turn between move a's end and move b's start, rad (0 where they are not joined).
double turn_between(const nurbs_io::LoadedCurve& a, const nurbs_io::LoadedCurve& b);

/// The blend tolerance where move a ends and b begins, as LinuxCNC's planner takes it
/// (tc.c, tcFindBlendTolerance): the smaller of the two moves' G64 P; exact path or stop: 0;
/// none for G64 without P.
std::optional<double> blend_tolerance(const nurbs_io::PathControl& a, const nurbs_io::PathControl& b);
/// LinuxCNC's naive-CAM tolerance (G64 Q; P where Q is not given), mm: canon (emccanon.cc,
/// linkable) merges straight feeds whose points lie within it of one line.
double naive_cam_tolerance(const nurbs_io::PathControl& c);

/// Whether LinuxCNC's canon may drop the point where move j ends and j + 1 begins, merging two
/// straight feeds into one (emccanon.cc, linkable): both lines, joined, the point within the
/// naive-CAM tolerance of the chord from move j's start to move j + 1's end. Near such a point
/// the controller's path may lie Q from the program's besides its blends' P.
bool mergeable_junction(const nurbs_io::Toolpath& program, std::size_t j);
/// Whether a junction among j - 1, j, j + 1 (those that exist) is mergeable.
bool near_mergeable_junction(const nurbs_io::Toolpath& program, std::size_t j);

/// How far along a move a blend cutting a corner of turn `turn_rad` by `tolerance_mm` reaches
/// (LinuxCNC's blendComputeParameters: cos(theta) P / (1 - sin(theta)), theta half the lines' angle), mm.
double blend_reach_at(double turn_rad, double tolerance_mm);

/// The largest share of the shorter move's length by which LinuxCNC 2.9 lets a blend cut a
/// corner (tc.c, tcFindBlendTolerance's tolerance_ratio): G64 without P blends that far at most.
inline constexpr double kBlendLengthRatio = 0.25;

/// How far along a move a blending controller may leave it before its end and join it after
/// its start, mm, and how far from the corner point it may pass: the cut is G64 P, at most a
/// quarter of the shorter move (kBlendLengthRatio; that quarter without P); the reach that of a
/// blend making that cut (blend_reach_at), at most the shorter move; 0 under G61.
struct BlendReach {
  double start_mm = 0, end_mm = 0;
  double start_cut_mm = 0, end_cut_mm = 0;
};
std::vector<BlendReach> blend_reach(const nurbs_io::Toolpath& program);

}  // namespace nurbs_verify
