#pragma once
// What one interpolation period reports. The per-period call never throws: everything it
// has to say travels in this struct (status code and flags), in the manner of Ruckig's
// Result.

#include <cstdint>

#include "nurbs/vec3.hpp"

namespace nurbs {

/// Stable integer codes; printed in traces and JSON.
enum class StepStatus : int {
  kFull = 0,      ///< an ordinary period: u advanced by the variant's update
  kLast = 1,      ///< the period that lands exactly on u_end (usually a partial step)
  kFinished = 2,  ///< called after the end: no motion, position stays at C(u_end)
};

/// Bit flags saying which documented safeguard shaped a period (0 on ordinary periods).
enum StepFlag : std::uint32_t {
  kFlagNone = 0,
  /// |C'| (nearly) vanished: the parameter step was capped by the second-order bound
  /// sqrt(2 V T / |C''|) (the step a pure C'' motion takes to cover V T), or the third-order
  /// one when C'' vanished too.
  kFlagDegenerateSpeed = 1u << 0,
  /// The curve stood still over a whole knot span (C', C'', C''' all zero there): the span
  /// was skipped within the same period.
  kFlagSkippedStationarySpan = 1u << 1,
  /// chord-limited: eq. 17 asked for less than kMinFeedFraction of the commanded feed
  /// (rho -> 0 at a cusp) and the floor was used, so the tool cannot stall.
  kFlagFeedFloor = 1u << 2,
  /// The planned step was below the parameter's resolution (u + du rounded back to u: a
  /// tiny knot span far from u = 0, where |C'| is huge): u moved by one unit of its last
  /// place instead, so the tool advances, by that parameter step's length.
  kFlagParameterResolution = 1u << 3,
  /// Eq. 10's second-order term took more than half of the first-order step (|C'| rising
  /// steeply within the period, near a pole of a rational curve's |C'|): the truncated
  /// series would shrink the step towards 0 period after period (a tool creeping towards a
  /// point it never passes), so the step is the root of the arc model eq. 10 inverts,
  /// |C'| du + <C',C''> / (2 |C'|) du^2 = V T.
  kFlagSeriesLimit = 1u << 4,
  /// The step's arc bound (arc_bound.hpp) came out over kMaxPeriodArcFactor x V_k T (a curve
  /// that curls, or whose speed |C'| varies by orders, within one step, so the local update
  /// misjudged its arc): the step was shortened until its bound is within.
  kFlagStepBounded = 1u << 5,
  /// predictor-corrector, chord-exact, lookahead: the step's five-node quadrature missed part of
  /// its arc and the correction on the resolved arc length (arc_correction.hpp) still did not
  /// hold the planned arc within kArcHeldResidual: the period's arc is not its V_k T.
  kFlagArcUnresolved = 1u << 6,
};

template <class Scalar>
struct Period {
  Scalar u_start{0};      ///< parameter at the start of the period
  Scalar u_end{0};        ///< parameter at the end of the period, u_{k+1}
  Vec3<Scalar> position;  ///< commanded position C(u_{k+1}), mm
  Scalar feed{0};         ///< feed V_k this period was planned with, mm/s (a planner's: its mean over the period)
  StepStatus status{StepStatus::kFull};
  std::uint32_t flags{kFlagNone};  ///< StepFlag bits
};

/// What a period called after the end reports: no motion, at C(u_end). Fills the caller's
/// `out` (already holding u_start) so that step() keeps returning one named object (NRVO:
/// returning a second object instead costs ~10 instructions a period, the instruction gate saw).
template <class Scalar>
void mark_finished(Period<Scalar>& out, const Vec3<Scalar>& position) noexcept {
  out.u_end = out.u_start;
  out.position = position;
  out.status = StepStatus::kFinished;
}

}  // namespace nurbs
