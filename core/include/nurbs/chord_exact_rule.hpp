#pragma once
// chord-exact: predictor-corrector whose feed also respects the curvature previewed over
// the coming step, so that the true chord error stays at or below e_max.

#include <cmath>
#include <cstdint>

#include "nurbs/chord_limited_rule.hpp"

namespace nurbs {

/// Re-planning rounds of the curvature preview per period.
inline constexpr int kCurvaturePreviewRounds = 3;
/// Share of the curvature-bound feed the preview plans with (dimensionless): the curvature
/// is sampled at three points of the step, not maximised.
inline constexpr double kCurvaturePreviewMargin = 0.98;
/// A step whose end moves slower than this share of its mean speed ends at a point where
/// C' = 0 (or within rounding of one), where the curvature formula is noise (dimensionless).
inline constexpr double kDegenerateEndSpeed = 1e-6;

template <class Scalar>
struct ChordExactRule : ChordLimitedRule<Scalar> {
  static constexpr const char* kName = "chord-exact";
  using ChordLimitedRule<Scalar>::ChordLimitedRule;

  /// The arc-corrected step, then the curvature preview.
  template <class Planner>
  void refine(const Planner& planner, const LocalGeometry<Scalar>& g, Scalar& feed, Scalar& du) const noexcept {
    du = planner.arc_corrected(du, feed);
    preview_curvature(planner, g, feed, du);
  }

 private:
  /// The chord of an arc of length s whose curvature stays below kappa deviates from it by at
  /// most s^2 kappa / 8 (the circle of curvature kappa is the worst case; eq. 14 is this bound
  /// with kappa taken at u_k only). Samples the curvature at the middle and the end of the
  /// coming step too, and where it is larger than at u_k, lowers the feed to
  /// V = sqrt(8 e_max / kappa_max) / T and plans the step again (kCurvaturePreviewRounds).
  template <class Planner>
  void preview_curvature(const Planner& planner, const LocalGeometry<Scalar>& g, Scalar& feed,
                         Scalar& du) const noexcept {
    using std::max;
    const Scalar kappa_k = curvature(g);
    const Scalar u = planner.u(), e = planner.settings().chord_tolerance, T = planner.settings().period;
    for (int round = 0; round < kCurvaturePreviewRounds; ++round) {
      const Scalar u_end = planner.u_end();
      const Scalar a = u + du < u_end ? u + du : u_end;
      // The chord's deviation of a short arc is s^2/8 times its curvature weighted towards
      // the middle (d'' = -kappa with d = 0 at both ends): (k_start + 2 k_mid + k_end) / 4.
      // Where the curvature peaks inside the step the middle's own value is the larger.
      const Scalar kappa_mid = curvature(planner.geometry_at((u + a) * Scalar(0.5)));
      const LocalGeometry<Scalar> at_a = planner.geometry_at(a);
      // At an end where C' = 0 the curvature grows like c / sqrt(sigma) (sigma the arc to the
      // point) and the formula is rounding noise: take 2 kappa_mid, which bounds that branch
      // (its chord deviates by 0.198 c s^1.5; (k_start + 4 k_mid) / 4 >= 0.208 c s^1.5)
      // (StressRegression.StepsIntoAnEndWhereCPrimeVanishesAfterASpeedPeakKeepTheirArcAndFeed).
      const bool degenerate_end = at_a.speed * (a - u) < Scalar(kDegenerateEndSpeed) * feed * T;
      const Scalar kappa_a = degenerate_end ? Scalar(2) * kappa_mid : curvature(at_a);
      const Scalar kappa = max(kappa_mid, (kappa_k + Scalar(2) * kappa_mid + kappa_a) * Scalar(0.25));
      if (!(kappa > Scalar(0))) return;
      const Scalar allowed = chord_error_feed_at_curvature(kappa, e, T) * Scalar(kCurvaturePreviewMargin);
      if (!(allowed < feed)) return;
      feed = max(allowed, planner.settings().feed * Scalar(kMinFeedFraction));
      std::uint32_t flags = kFlagNone;
      du = planner.safeguarded(taylor2_increment(g, feed, T), feed, flags);
      if (Planner::correctable(flags)) du = planner.arc_corrected(du, feed);
    }
  }
};

}  // namespace nurbs
