#pragma once
// taylor2-accel: chord-limited's feed with the tangential-acceleration term eq. 8 drops.

#include <cstdint>

#include "nurbs/chord_limited_rule.hpp"

namespace nurbs {

/// taylor2-accel: chord-limited's feed with eq. 10 completed by the tangential acceleration
/// term the paper's eq. 8 drops (Farouki & Tsai 2001): with V changing by A = dV/dt,
///   d^2u/dt^2 = A / |C'| - V^2 <C', C''> / |C'|^4,
/// A taken as (V_k - V_{k-1}) / T, the feed schedule's slope into this period (the feed it
/// leads to clamped to [floor, V_c]). The period
/// then plans V_k T + A T^2 / 2, and reports its mean feed V_k + A T / 2 (the feed the
/// fluctuation is measured against).
template <class Scalar>
struct Taylor2AccelRule : ChordLimitedRule<Scalar> {
  static constexpr const char* kName = "taylor2-accel";
  using ChordLimitedRule<Scalar>::ChordLimitedRule;
  Scalar feed(const LocalGeometry<Scalar>& g, const InterpolationSettings<Scalar>& s, std::uint32_t& flags) noexcept {
    const Scalar v = ChordLimitedRule<Scalar>::feed(g, s, flags);
    // The slope continues into this period, but the feed it leads to stays within
    // [floor, V_c]: the schedule never asks for more than the command.
    Scalar v_end = previous_ > Scalar(0) ? v + (v - previous_) : v;
    if (v_end > s.feed) v_end = s.feed;
    if (v_end < this->min_feed) v_end = this->min_feed;
    accel_ = (v_end - v) / s.period;
    previous_ = v;
    return v + accel_ * s.period * Scalar(0.5);
  }
  Scalar increment(const LocalGeometry<Scalar>& g, const Scalar& mean_feed, const Scalar& T) const noexcept {
    const Scalar v = mean_feed - accel_ * T * Scalar(0.5);  // V_k at the period's start
    return taylor2_increment(g, v, T) + accel_ * T * T * Scalar(0.5) * g.inv_speed;
  }
  void reset() noexcept { previous_ = Scalar(0), accel_ = Scalar(0); }

 private:
  Scalar previous_{0};  ///< V_{k-1}, mm/s (0 before the first period)
  Scalar accel_{0};     ///< A, mm/s^2
};

}  // namespace nurbs
