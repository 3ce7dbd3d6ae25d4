#pragma once
// A lower bound on the machining time of any motion that keeps the feed at or below a
// sampled feed limit, |a| <= A_max and |jerk| <= J_max: the time no jerk-limited planner can
// beat. The jerk-free bound (nurbs::time_optimal_bound) ignores J_max, so on a short curve
// with deep feed dips it sits far below what any machine can do; this one says how far.
// Independent of the core's planner (it shares no code with nurbs::plan_feed_profile).
//
// The argument. Checkpoints are the start, the end and the binding minima of the limit
// (where the jerk-free profile touches it): at checkpoint i, passed at time t_i, the feed
// is at most m_i (its limit) and the acceleration is some alpha_i in [-A, A] (0 at rest or
// where m_i = 0: the feed cannot dip below 0). Because a changes at most J per second and
// never exceeds A,
//   after:  v(t_i + r) <= m_i + F(alpha_i, r),    F(alpha, r) = int_0^r min(A, alpha + J x) dx
//   before: v(t_i - r) <= m_i + F(-alpha_i, r),
// and v <= V_max always. So the distance D_i between checkpoints i and i+1 satisfies
//   D_i <= int_0^{T_i} min(m_i + F(alpha_i, r), m_{i+1} + F(-alpha_{i+1}, T_i - r), V_max) dr,
// which bounds the time T_i = t_{i+1} - t_i from below given the two accelerations. The
// total is bounded by the minimum over every choice of the alphas: a chain, minimised by
// dynamic programming over cells of [-A, A], each cell taking the end of its range that
// makes its neighbours' envelopes largest (so the cell bound is below every alpha inside).
// Every feasible motion meets these weaker constraints, so none is faster than the bound.

#include <cstddef>
#include <vector>

namespace nurbs_verify {

/// Cells of [-A, A] the dynamic programme splits each checkpoint's acceleration into: the
/// bound rises towards the exact relaxation as they get finer (paper-table1 at the documented
/// setting: 0.7417 s with 16 cells, 0.7462 s with 32, 0.7486 s with 64, 0.7499 s with 128
/// (0.36 s), 0.7505 s with 256 (1.5 s); the exact relaxation lies a little above).
inline constexpr int kJerkBoundAccelCells = 128;

struct JerkBoundInput {
  std::vector<double> s;                   ///< arc length of each sample, mm (strictly increasing, from 0)
  std::vector<double> limit;               ///< feed limit at each sample, mm/s (>= 0)
  double max_feed = 0;                     ///< V_max, mm/s
  double accel = 0;                        ///< A_max, mm/s^2
  double jerk = 0;                         ///< J_max, mm/s^3
  double start_feed = 0;                   ///< mm/s (the machine is at rest before a start at 0)
  double end_feed = 0;                     ///< mm/s
  int accel_cells = kJerkBoundAccelCells;  ///< cells of [-A, A] per checkpoint (>= 1)
};

struct JerkBound {
  double time_s = 0;            ///< the lower bound, s
  std::size_t checkpoints = 0;  ///< start, binding minima, end
};

/// The bound; throws std::invalid_argument for unordered samples or non-positive bounds.
JerkBound jerk_limited_time_bound(const JerkBoundInput& in);

}  // namespace nurbs_verify
