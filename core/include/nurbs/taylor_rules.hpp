#pragma once
// taylor1 and taylor2: the parameter update of eq. 10, cut after its first or second term,
// at the commanded feed.

#include <cstdint>

#include "nurbs/interpolator.hpp"
#include "nurbs/parameter_update.hpp"
#include "nurbs/rule.hpp"

namespace nurbs {

/// taylor1: u_{k+1} = u_k + V T / |C'(u_k)|, the first term of eq. 10, at the commanded feed.
template <class Scalar>
struct Taylor1Rule : RuleDefaults {
  static constexpr const char* kName = "taylor1";
  static constexpr bool kNeedsChordTolerance = false;
  explicit Taylor1Rule(const InterpolationSettings<Scalar>&) {}
  Scalar feed(const LocalGeometry<Scalar>&, const InterpolationSettings<Scalar>& s, std::uint32_t&) const {
    return s.feed;
  }
  Scalar increment(const LocalGeometry<Scalar>& g, const Scalar& feed, const Scalar& T) const {
    return taylor1_increment(g, feed, T);
  }
};

/// taylor2: the paper's eq. 10 at the commanded feed.
template <class Scalar>
struct Taylor2Rule : RuleDefaults {
  static constexpr const char* kName = "taylor2";
  static constexpr bool kNeedsChordTolerance = false;
  explicit Taylor2Rule(const InterpolationSettings<Scalar>&) {}
  Scalar feed(const LocalGeometry<Scalar>&, const InterpolationSettings<Scalar>& s, std::uint32_t&) const {
    return s.feed;
  }
  Scalar increment(const LocalGeometry<Scalar>& g, const Scalar& feed, const Scalar& T) const {
    return taylor2_increment(g, feed, T);
  }
};

}  // namespace nurbs
