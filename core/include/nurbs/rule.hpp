#pragma once
// What a variant is: a Rule that BasicInterpolator runs once per period. The interface:
//   static constexpr const char* kName;          the variant's command-line name
//   static constexpr bool kNeedsChordTolerance;  whether settings.chord_tolerance must be > 0
//   explicit Rule(const InterpolationSettings<Scalar>&);
//   Scalar feed(g, settings, flags);             this period's V_k, mm/s (may set a flag)
//   Scalar increment(g, feed, T) const;          the parameter step for that feed
//   void refine(planner, g, feed, du) const;     optional: improve (feed, du) once the
//                                                safeguards found the period ordinary
//   void reset();                                optional: forget the memory of past periods
// BasicInterpolator owns everything the variants share: the state, the safeguards at
// degenerate points, the end of the curve. `planner` (BasicInterpolator::Planner) lends a
// refine() the interpolator's own tools: the safeguarded step, the arc corrector, the local
// geometry at another parameter.

#include "nurbs/local_geometry.hpp"

namespace nurbs {

/// The optional parts of a Rule, doing nothing; a rule derives from it and hides what it needs.
struct RuleDefaults {
  /// Leaves the period's feed and step as feed() and increment() planned them.
  template <class Planner, class Scalar>
  void refine(const Planner&, const LocalGeometry<Scalar>&, Scalar&, Scalar&) const noexcept {}
  /// A rule without memory has nothing to forget.
  void reset() noexcept {}
};

}  // namespace nurbs
