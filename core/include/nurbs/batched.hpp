#pragma once
// The batched interpolator: many independent channels advanced one period per call, SIMD
// lanes across channels. Each channel has its own curve, feed, period and chord tolerance;
// each follows the scalar chord-limited rule (eq. 10 with the feed of eq. 15-17) lane for
// lane. The lane count B is the vector width of the target picked at start-up by Google
// Highway's runtime dispatch (AVX-512: 8 doubles, AVX2: 4, SSE4/NEON: 2).
//
// The common period runs in SIMD: the feed and the update from the lane's local geometry,
// Estrin's scheme on the lane's cached span coefficients, the quotient rule, the arc
// screen (arc_screen.hpp) and the next local geometry, written to match the scalar code
// operation for operation. A lane whose period needs a safeguard (degenerate speed, feed
// floor, stationary span, a step the arc screen does not clear), crosses a knot or reaches the end
// of its curve is handed, for that period, to a scalar BasicInterpolator holding the same
// state, so the two can never diverge in those cases either.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "nurbs/basic_interpolator.hpp"
#include "nurbs/variants.hpp"

namespace nurbs {

/// Structure-of-arrays state of every lane (padded to a multiple of B). Public for the
/// SIMD kernel; users read results through BatchedChordLimited's accessors.
struct BatchedLanes {
  std::size_t count = 0;   ///< lanes, padded to a multiple of the lane width
  std::size_t terms = 0;   ///< polynomial terms: max degree + 1 (lower degrees padded with zeros)
  std::size_t stride = 0;  ///< coefficient slots per span: terms rounded up to a power of two
  int stride_shift = 0;    ///< log2(4 * stride): span slot to element index by a shift
  // State between periods.
  std::vector<double> u;
  std::vector<std::int64_t> span;
  std::vector<double> c0x, c0y, c0z, c1x, c1y, c1z, c2x, c2y, c2z;  // C, C', C'' at u
  // Their LocalGeometry (local_geometry.hpp), as the scalar code keeps it.
  std::vector<double> g_speed2, g_speed, g_inv_speed, g_inv_speed2, g_second_order, g_bend;
  std::vector<std::int64_t> active;  // 1 until the lane's last period (0 for padding)
  // Constants of each lane.
  std::vector<double> feed, period, rho_c, min_feed, u_end, end_snap;
  std::vector<std::int64_t> knot_offset, coeff_offset;
  std::vector<std::int64_t> slot_base;  // (this lane's first span slot) - degree: slot = slot_base + span
  std::vector<std::int64_t> rational;   // 0: all weights 1 (the scalar code then skips the quotient rule)
  // All lanes' data, flat: knots; stationary flags per span (1.0 / 0.0, indexed like the
  // knots); span origins and arc screens (M2 / 2, arc_screen.hpp); coefficients (span-major,
  // stride per span, 4 per coefficient).
  std::vector<double> knots, stationary, origins, screens, coeffs;
  // The current span of each lane, cached in SoA form so the SIMD period needs no gather:
  // coefficient k, component c of lane i at span_coef[(k * 4 + c) * count + i]; the span's
  // origin, its end knot, whether it is stationary, its arc screen. Refreshed when a lane's span
  // changes (the scalar code handles those periods).
  std::vector<double> span_coef, span_origin, span_end, span_stationary, span_screen;
  // Results of the last period.
  std::vector<double> out_u_start, out_feed;
  std::vector<std::int64_t> out_status, out_flags;
  std::vector<std::int64_t> needs_scalar;  // set by the kernel: run this lane's period in scalar
};

/// Lane width of the SIMD target chosen at start-up (doubles per vector).
std::size_t batched_lane_width();
/// Name of that target ("AVX3", "AVX2", "SSE4", "NEON", "EMU128", ...).
const char* batched_target_name();

/// Runs the SIMD period over every lane (dispatched). Exposed for tests and benchmarks.
void batched_step_kernel(BatchedLanes& lanes) noexcept;

class BatchedChordLimited {
 public:
  struct Channel {
    const NurbsCurve<double>* curve;         ///< must outlive the interpolator
    InterpolationSettings<double> settings;  ///< feed, period and chord tolerance of this channel
  };

  /// Any number of channels (processed B at a time). Allocates here, never in step().
  /// Throws std::invalid_argument for bad settings.
  explicit BatchedChordLimited(const std::vector<Channel>& channels);

  /// Advance every unfinished channel one period. Never allocates, never throws. Results
  /// are in the accessors below, indexed by channel.
  void step() noexcept;
  void reset() noexcept;
  bool finished() const noexcept;
  std::size_t channels() const noexcept { return channels_.size(); }

  /// The last period of channel i, as the scalar interpolators report it.
  Period<double> period(std::size_t i) const noexcept;
  /// How many of the last step()'s periods went through the scalar path (diagnostics).
  std::size_t scalar_periods() const noexcept { return scalar_periods_; }

 private:
  void refresh_span(std::size_t i) noexcept;
  void store_lane(std::size_t i, const BasicInterpolator<double, ChordLimitedRule<double>>::State& s);

  std::vector<Channel> channels_;
  std::vector<std::unique_ptr<BasicInterpolator<double, ChordLimitedRule<double>>>> scalar_;
  BatchedLanes lanes_;
  std::size_t scalar_periods_ = 0;
};

}  // namespace nurbs
