#pragma once
// The interpolator variants and the one place that maps their names to implementations.
// Each scalar variant is a Rule of its own header (rule.hpp says what a Rule is);
// BasicInterpolator runs it.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "nurbs/basic_interpolator.hpp"
#include "nurbs/chord_exact_rule.hpp"
#include "nurbs/chord_limited_rule.hpp"
#include "nurbs/lookahead.hpp"
#include "nurbs/predictor_corrector_rule.hpp"
#include "nurbs/taylor2_accel_rule.hpp"
#include "nurbs/taylor_rules.hpp"

namespace nurbs {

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
