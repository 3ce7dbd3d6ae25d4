#pragma once
// The scalar interpolator variants (the paper's section 3) and the one place that maps
// their names to implementations. Each Rule says how this period's feed is chosen and how
// far u moves for it; BasicInterpolator does the rest.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "nurbs/basic_interpolator.hpp"
#include "nurbs/lookahead.hpp"
#include "nurbs/parameter_update.hpp"

namespace nurbs {

/// What a rule asks of BasicInterpolator beyond feed() and increment().
struct RuleOptions {
  static constexpr bool kArcCorrection = false;       ///< correct the step to arc = V T
  static constexpr bool kCurvatureLookahead = false;  ///< lower V by the curvature over the step
  void reset() noexcept {}                            ///< a rule with memory forgets it here
};

/// taylor1: u_{k+1} = u_k + V T / |C'(u_k)|, the first term of eq. 10, at the commanded feed.
template <class Scalar>
struct Taylor1Rule : RuleOptions {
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
struct Taylor2Rule : RuleOptions {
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

/// chord-limited: eq. 10 with the feed of eq. 16-17 (rho from eq. 15).
template <class Scalar>
struct ChordLimitedRule : RuleOptions {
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

/// predictor-corrector: chord-limited's feed, eq. 10's step as the prediction, then Newton
/// on the step's arc length (Gauss-Legendre) so that it covers exactly V_k T.
template <class Scalar>
struct PredictorCorrectorRule : ChordLimitedRule<Scalar> {
  static constexpr const char* kName = "predictor-corrector";
  static constexpr bool kArcCorrection = true;
  using ChordLimitedRule<Scalar>::ChordLimitedRule;
};

/// chord-exact: predictor-corrector whose feed also respects the curvature sampled over the
/// coming step (middle and end), so the true chord error stays at or below e_max.
template <class Scalar>
struct ChordExactRule : ChordLimitedRule<Scalar> {
  static constexpr const char* kName = "chord-exact";
  static constexpr bool kArcCorrection = true;
  static constexpr bool kCurvatureLookahead = true;
  using ChordLimitedRule<Scalar>::ChordLimitedRule;
};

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

enum class Variant { kTaylor1, kTaylor2, kChordLimited, kTaylor2Accel, kPredictorCorrector, kChordExact, kLookahead };

/// Every variant the commanded feed, period and chord tolerance alone define, in the order
/// tables list them (`--variant all`). lookahead also needs the motion bounds
/// (InterpolationSettings::max_accel, max_jerk) and is named on its own.
inline constexpr std::array<Variant, 6> kAllVariants = {Variant::kTaylor1,
                                                        Variant::kTaylor2,
                                                        Variant::kChordLimited,
                                                        Variant::kTaylor2Accel,
                                                        Variant::kPredictorCorrector,
                                                        Variant::kChordExact};

constexpr const char* variant_name(Variant v) noexcept {
  switch (v) {
    case Variant::kTaylor1: return Taylor1Rule<double>::kName;
    case Variant::kTaylor2: return Taylor2Rule<double>::kName;
    case Variant::kChordLimited: return ChordLimitedRule<double>::kName;
    case Variant::kTaylor2Accel: return Taylor2AccelRule<double>::kName;
    case Variant::kPredictorCorrector: return PredictorCorrectorRule<double>::kName;
    case Variant::kChordExact: return ChordExactRule<double>::kName;
    case Variant::kLookahead: return LookaheadInterpolator<double>::kName;
  }
  return "?";
}

constexpr bool variant_needs_chord_tolerance(Variant v) noexcept {
  return v == Variant::kChordLimited || v == Variant::kTaylor2Accel || v == Variant::kPredictorCorrector ||
         v == Variant::kChordExact || v == Variant::kLookahead;
}

/// True for the variants that plan the feed under acceleration and jerk bounds.
constexpr bool variant_needs_motion_limits(Variant v) noexcept { return v == Variant::kLookahead; }

/// Every variant's command-line name, kAllVariants' order then lookahead, separated by ", "
/// (for help texts and error messages).
inline std::string variant_names() {
  std::string out;
  for (Variant v : kAllVariants) out += std::string(variant_name(v)) + ", ";
  return out + variant_name(Variant::kLookahead);
}

/// The variant called `name` on command lines, or nothing.
inline std::optional<Variant> parse_variant(std::string_view name) noexcept {
  for (Variant v : kAllVariants)
    if (name == variant_name(v)) return v;
  if (name == variant_name(Variant::kLookahead)) return Variant::kLookahead;
  return std::nullopt;
}

/// A ready interpolator at u_begin. Throws std::invalid_argument for bad settings.
template <class Scalar>
std::unique_ptr<Interpolator<Scalar>> make_interpolator(Variant v, const NurbsCurve<Scalar>& curve,
                                                        const InterpolationSettings<Scalar>& s) {
  switch (v) {
    case Variant::kTaylor1: return std::make_unique<BasicInterpolator<Scalar, Taylor1Rule<Scalar>>>(curve, s);
    case Variant::kTaylor2: return std::make_unique<BasicInterpolator<Scalar, Taylor2Rule<Scalar>>>(curve, s);
    case Variant::kChordLimited: return std::make_unique<BasicInterpolator<Scalar, ChordLimitedRule<Scalar>>>(curve, s);
    case Variant::kTaylor2Accel: return std::make_unique<BasicInterpolator<Scalar, Taylor2AccelRule<Scalar>>>(curve, s);
    case Variant::kPredictorCorrector:
      return std::make_unique<BasicInterpolator<Scalar, PredictorCorrectorRule<Scalar>>>(curve, s);
    case Variant::kChordExact: return std::make_unique<BasicInterpolator<Scalar, ChordExactRule<Scalar>>>(curve, s);
    case Variant::kLookahead: return std::make_unique<LookaheadInterpolator<Scalar>>(curve, s);
  }
  throw std::invalid_argument("unknown interpolator variant");
}

}  // namespace nurbs
