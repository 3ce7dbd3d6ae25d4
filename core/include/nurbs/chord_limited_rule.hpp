#pragma once
// chord-limited: the paper's interpolator, eq. 10 with the feed of eq. 16-17.

#include <cstdint>

#include "nurbs/interpolator.hpp"
#include "nurbs/parameter_update.hpp"
#include "nurbs/period.hpp"
#include "nurbs/rule.hpp"

namespace nurbs {

/// Lowest feed a variant may plan, as a fraction of the commanded feed (chord-limited and
/// its successors). Eq. 17 gives 0 at a cusp (rho = 0), which would stall the tool; the
/// floor keeps it moving and the period says so (kFlagFeedFloor).
inline constexpr double kMinFeedFraction = 1e-3;

/// chord-limited: eq. 10 with the feed of eq. 16-17 (rho from eq. 15).
template <class Scalar>
struct ChordLimitedRule : RuleDefaults {
  static constexpr const char* kName = "chord-limited";
  static constexpr bool kNeedsChordTolerance = true;
  explicit ChordLimitedRule(const InterpolationSettings<Scalar>& s)
      : rho_c(critical_radius(s.feed, s.period, s.chord_tolerance)), min_feed(s.feed * Scalar(kMinFeedFraction)) {}
  Scalar feed(const LocalGeometry<Scalar>& g, const InterpolationSettings<Scalar>& s, std::uint32_t& flags) const {
    const Scalar v = chord_limited_feed(g, s.feed, rho_c);
    if (v >= min_feed) return v;
    flags |= kFlagFeedFloor;
    return min_feed;
  }
  Scalar increment(const LocalGeometry<Scalar>& g, const Scalar& feed, const Scalar& T) const {
    return taylor2_increment(g, feed, T);
  }
  Scalar rho_c;     ///< critical radius of eq. 16, mm
  Scalar min_feed;  ///< kMinFeedFraction * V_c, mm/s
};

}  // namespace nurbs
