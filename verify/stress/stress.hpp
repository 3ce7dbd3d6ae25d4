#pragma once
// The seeded stress suite: random valid curves with the degeneracies a controller meets
// (repeated and collinear control points, cusps, curves that double back, knots of
// multiplicity up to p, spans differing by 1e6, weights 1e-3..1e3, micrometre to metre
// sizes) and random run settings, each run through every variant and checked against the
// invariants every period must keep. A case is replayable from (seed, index) alone.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "nurbs/variants.hpp"
#include "nurbs_io/curve_file.hpp"

namespace nurbs_plugin {
class Plugin;     // nurbs_plugin/host.hpp
class CallWatch;  // nurbs_plugin/call_watch.hpp
}  // namespace nurbs_plugin

namespace nurbs_stress {

struct StressCase {
  std::uint64_t seed = 0, index = 0;
  nurbs_io::CurveData curve;
  double feed_mm_s = 0, period_s = 0, chord_tol_mm = 0;
  double polygon_length_mm = 0;  ///< control-polygon length: an upper bound of the curve's length
  /// lookahead's bounds (drawn after everything else, so the rest of a case is what it was
  /// before lookahead existed): A 10-1e5 mm/s^2, J 1e2-1e8 mm/s^3, A_n none or 10-1e5,
  /// start and end feeds 0 or up to the commanded feed.
  double max_accel = 0, max_jerk = 0, normal_accel = 0, start_feed = 0, end_feed = 0;
  std::string degeneracies;  ///< what the generator planted, for the report
};

/// Periods a case may plan at its commanded feed (the generator rescales to stay below).
inline constexpr double kMaxEstimatedPeriods = 20000;

/// The case `index` of stream `seed` (the same numbers with any C++ library: mt19937_64 and
/// hand-written distributions, no std:: distribution; only std::pow comes from libm).
StressCase make_case(std::uint64_t seed, std::uint64_t index);

/// The curl companion of case `index`: the class where a period can cut a loop off the curve
/// while its chord stays short, drawn from a stream of its own (the classic case stays as it
/// was): degree 1-6 (1-3 in 70 %), p + 1 to kCurlMaxPoints points, weights kCurlWeightMin ..
/// kCurlWeightMax, runs of equal points with a light weight before and a heavy one after, knots
/// of multiplicity up to p, a whole curve 0.5 to 50 periods long at 50-500 mm/s, T 125 us-1 ms.
StressCase make_curl_case(std::uint64_t seed, std::uint64_t index);
inline constexpr int kCurlMaxPoints = 12;
inline constexpr double kCurlWeightMin = 0.0316227766016838;  ///< 10^-1.5
inline constexpr double kCurlWeightMax = 31.6227766016838;    ///< 10^1.5

struct Failure {
  std::string variant;
  std::string what;
};

/// The largest value of one figure over a sweep, with the case and variant it came from; ties
/// go to the lower case, then the variant name, so that any split of the cases gives the same.
struct Worst {
  double value = 0;
  std::uint64_t case_index = 0;
  std::string variant;  ///< empty: no value yet
  /// Keeps the larger of this and (value, case_index, variant).
  void fold(double v, std::uint64_t index, const std::string& name);
  void fold(const Worst& w) {
    if (!w.variant.empty()) fold(w.value, w.case_index, w.variant);
  }
};

/// A plug-in's heap allocations in step(), over its runs: a real-time property, judged apart
/// from the geometry (nurbs-stress --fail-on-allocations makes them failures).
struct StepAllocations {
  std::uint64_t runs = 0, runs_allocating = 0, allocations = 0, periods = 0;
  Worst per_period;  ///< the run with the most allocations per period
  void fold(const StepAllocations& a) {
    runs += a.runs;
    runs_allocating += a.runs_allocating;
    allocations += a.allocations;
    periods += a.periods;
    per_period.fold(a.per_period);
  }
};

/// What the runs of a set of cases measured, besides their failures: counts and worst figures.
struct StressFigures {
  std::uint64_t runs = 0, periods = 0;
  /// Largest arc of a period over its V_k T, by its upper bound (plain runs, one-ulp steps
  /// aside; limit gates::kMaxStepArcFactor).
  Worst arc_per_feed_period;
  /// Largest number of periods over the stall bound 3 L / (V_min T) + 2 spans + 8 (plain runs; limit 1).
  Worst periods_per_stall_bound;
  /// Each plug-in's, by its name.
  std::map<std::string, StepAllocations> plugin_allocations;
  void fold(const StressFigures& f) {
    runs += f.runs;
    periods += f.periods;
    arc_per_feed_period.fold(f.arc_per_feed_period);
    periods_per_stall_bound.fold(f.periods_per_stall_bound);
    for (const auto& [name, a] : f.plugin_allocations) plugin_allocations[name].fold(a);
  }
};

/// Runs the case through every variant in `variants` (and the batched variant when
/// `batched`) and returns every broken invariant: a NaN or infinity, u not strictly
/// increasing, an end other than u_end or more than 1e-9 mm from the last control point,
/// a stall (more periods than 3 L / (V_min T) + 2 spans + 8, L the control polygon's
/// length, an upper bound of the curve's), a feed above the commanded one, an
/// allocation in the per-period call, a batched lane unequal to its scalar twin; for
/// lookahead also more periods than its plan's duration / T + 2.
/// `allocations` counts heap allocations of the process (nullptr: not checked); `figures`, when
/// given, gets the case's runs folded in.
std::vector<Failure> check_case(const StressCase& c, const std::vector<nurbs::Variant>& variants, bool batched,
                                std::size_t (*allocations)(), StressFigures* figures = nullptr);

/// How a plug-in's allocations in step() are judged: counted as its own figure, or failures too.
enum class AllocationVerdict { kCounted, kFailure };

/// The case through a plug-in's interpolator (nurbs-stress --plugin), every period held to the
/// geometric invariants of the built-ins (create() refusing is a failure), every call of it
/// under `watch` (null: unwatched); its allocations go to figures->plugin_allocations, and are
/// failures only under AllocationVerdict::kFailure.
std::vector<Failure> check_plugin_case(const StressCase& c, const nurbs_plugin::Plugin& plugin,
                                       nurbs_plugin::CallWatch* watch, std::size_t (*allocations)(),
                                       StressFigures* figures = nullptr,
                                       AllocationVerdict verdict = AllocationVerdict::kCounted);

/// One line describing a case (for failure reports).
std::string describe(const StressCase& c);

}  // namespace nurbs_stress
