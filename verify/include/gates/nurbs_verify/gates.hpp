#pragma once
// Every pass/fail rule of the suite in one place: the gates of nurbs-verify (every run's,
// a plug-in's, a lookahead run's), the plug-in host's period cap, the invariants of
// nurbs-stress and the tolerances of the baseline tests, each a named constant with its unit
// and the reason for its value. The README's "Numerical guarantees" table lists the same names.

#include <cstddef>

namespace nurbs_verify::gates {

// --- nurbs-verify: every run, without any option ----------------------------------------

/// A period covering more than this x V_k T is a failed run (dimensionless): the first-order
/// Taylor step overshoots by up to 71 % on the bundled curves (taylor1, butterfly, 100 mm/s),
/// a runaway step by orders (an interior weight of 1e4: 80 V T in one period).
inline constexpr double kMaxStepArcFactor = 3;

/// A float run ends on u_end as float rounds it: |last u - u_end| <= this x max(|u_begin|,
/// |u_end|, 1) (dimensionless, float's epsilon); a double run ends on u_end exactly.
inline constexpr double kFloatEndParameterRelTol = 1.1920928955078125e-07;

// --- nurbs-verify: a plug-in's run (nurbs_plugin/host.hpp), never trusted ----------------

/// Periods a plug-in's run may take: this x the estimate L / (V T) (L the control polygon's
/// length, >= the curve's) + kPluginPeriodCapMargin; beyond, it "never finishes" (exit 1).
inline constexpr double kPluginPeriodCapFactor = 4;
inline constexpr std::size_t kPluginPeriodCapMargin = 1000;
/// Seconds one call of a plug-in (create, step, destroy) may take (--plugin-time-limit): a
/// period takes ~1e-7 s, a create() a curve's setup; one still running after this never returns.
inline constexpr double kPluginCallTimeLimitS = 10;
/// Seconds a plug-in's whole run may take (--plugin-run-limit): calls each within the call limit
/// still add up. Once it has run kPluginRunEstimateAfterS, a run whose pace so far would need
/// longer for the periods L / (V T) estimates is stopped then, with the estimate.
inline constexpr double kPluginRunTimeLimitS = 600;
inline constexpr double kPluginRunEstimateAfterS = 1;
/// Under --isolate the parent stops a child from which no record came for the time limit plus
/// this, s: the child's own watch reports first; this is the backstop for one that cannot.
inline constexpr double kPluginIsolateBackstopS = 5;
/// Address space of an --isolate child (RLIMIT_AS), bytes: a plug-in that asks for more is
/// refused the memory instead of given the machine's (not under AddressSanitizer, whose shadow
/// memory alone is larger).
inline constexpr unsigned long long kPluginIsolateAddressSpaceBytes = 8ull << 30;
/// Plug-in calls that never returned a process leaves running (each on its own thread, at idle
/// priority) before it runs no more plug-in calls: a bound on the threads a hanging code costs.
inline constexpr std::size_t kPluginMaxAbandonedCalls = 32;
/// Messages of a plug-in's run kept for the report (nurbs_plugin_period.message), and lines
/// it printed on stdout kept (all are counted): a plug-in that writes every period writes 1e6.
inline constexpr std::size_t kPluginKeptMessages = 20;
/// A plug-in's commanded position within this of the reference's C(u_end), mm: far above a
/// double evaluation's rounding (1e-13 on the bundled curves), far below any machine's resolution.
inline constexpr double kPluginPositionTolMm = 1e-6;

// --- nurbs-verify: a lookahead run against the limits it was planned under -------------

/// Measured tangential acceleration <= this x A_max (dimensionless): the finite difference
/// of two period arcs sees the S-curve's acceleration averaged over a period, ~0.5 % off.
inline constexpr double kAccelLimitFactor = 1.01;
/// Measured jerk <= this x J_max (dimensionless): a second difference of period arcs, noisier.
inline constexpr double kJerkLimitFactor = 1.05;
/// Measured normal acceleration <= this x A_n,max (dimensionless): rho is taken at u_k only.
inline constexpr double kNormalAccelLimitFactor = 1.01;
/// Measured feed (arc / T) <= (1 + this) x V_max (dimensionless): rounding of the arc only.
inline constexpr double kFeedLimitRelTol = 1e-9;
/// The last commanded position within this of C(u_end), mm: the end is evaluated exactly.
inline constexpr double kEndPositionTolMm = 1e-9;

// --- nurbs-stress: the invariants every period of a random case keeps -------------------

/// Pieces a period's arc is split into at most, halving the widest first, before its certified
/// bracket [sum of chords, sum of control polygons] decides it against kMaxStepArcFactor (an
/// undecided bracket goes to the Taylor models; what they leave undecided fails).
inline constexpr int kStressArcMaxPieces = 1024;
/// Pieces a knot span of a period the certified Taylor models may evaluate where the bracket
/// did not decide (certified_arc_length's own budget is 512): on curves whose weights the double
/// intervals cannot tell from 0 it never narrows, and would spend the whole budget each call.
inline constexpr std::size_t kStressCertifiedArcPiecesPerSpan = 32;
/// An arc at most this long is the curve standing still, mm: far below any step nurbs-stress
/// plans (its shortest V T is 3e-5 mm), above the reference's resolution of a stationary span.
inline constexpr double kStressStandstillArcMm = 1e-12;
/// A bracket that had to be halved is narrowed on to this relative width (dimensionless), so
/// that the sweep's worst arc figure is the arc's, not the limit's.
inline constexpr double kStressArcResolution = 1e-3;
/// A period's feed may exceed the commanded one by this (dimensionless): a time law's mean feed
/// (s(t_k+1) - s(t_k)) / T rounds by ulp(s) / T, 1e-12 of V on a curve of 1e3 mm at V T = 0.1 mm;
/// 1e-9 covers curves to 1e6 mm.
inline constexpr double kStressFeedRelTol = 1e-9;
/// Hard cap on periods, so a stall fails instead of hanging: kStallCapFactor L / (V T) +
/// kStallCapSlack, L the control polygon's length (>= the curve's). A run that holds the
/// feed floor over more than ~5 % of the curve meets it.
inline constexpr double kStallCapFactor = 50;
inline constexpr double kStallCapSlack = 1000;
/// A lookahead plan longer than kPlanCapFactor x that cap + kPlanCapSlack periods is refused.
inline constexpr double kPlanCapFactor = 100;
inline constexpr double kPlanCapSlack = 1e5;
/// Stall bound on a finished run: kStallBoundFactor L / (V_min T) + kStallBoundPerSpan
/// periods per knot span + kStallBoundSlack. x3 for the arcs eq. 10 falls short of V T near
/// cusps and knots; two short periods per span (a step into a span planned with the
/// previous span's |C'|).
inline constexpr double kStallBoundFactor = 3;
inline constexpr double kStallBoundPerSpan = 2;
inline constexpr double kStallBoundSlack = 8;
/// lookahead follows its plan: at most ceil(duration / T) + this periods.
inline constexpr double kPlanPeriodSlack = 2;

// --- Baseline tests: a stored run measured again --------------------------------------

/// Relative tolerance on the measured metrics (dimensionless): legitimate changes of
/// rounding (compiler, FMA, CPU) move them ~1e-13; a change of algorithm far more.
inline constexpr double kBaselineRelTol = 1e-9;
/// Absolute floor of that comparison, mm (metrics that are ~0, a line's chord error).
inline constexpr double kBaselineAbsTolMm = 1e-12;
/// float runs (dimensionless): 24-bit rounding moves metrics ~1e-6 when the order of
/// operations changes; a real regression moves them by more than this.
inline constexpr double kBaselineFloatRelTol = 1e-3;
/// Rounding-level metrics are bounded, not pinned: end error <= stored + this, mm.
inline constexpr double kBaselineEndErrorSlackMm = 1e-12;
/// Evaluation error <= kBaselineEvalErrorFactor x stored + kBaselineEvalErrorSlackMm.
inline constexpr double kBaselineEvalErrorFactor = 10;
inline constexpr double kBaselineEvalErrorSlackMm = 1e-13;

}  // namespace nurbs_verify::gates
