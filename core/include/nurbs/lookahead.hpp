#pragma once
// The look-ahead variant: the feed planned before motion on the whole curve
// (feed_profile.hpp: chord-error, normal-acceleration and V_max limits, backward/forward
// scans, jerk-limited joins), then interpolated period by period with exact arc-length
// steps: period k covers s(t_{k+1}) - s(t_k) of the planned profile, the step in u predicted
// from the planner's (s, u) samples and corrected by Newton on the arc length
// (arc_correction.hpp, the predictor-corrector's corrector).
//
// Whole-curve planning, not a window: the planner needs every slow-down ahead of the tool
// within the jerk-limited stopping distance from V_max (s_curve(V_max, 0).distance, 4.5 mm
// at 100 mm/s, 2,000 mm/s^2, 50,000 mm/s^3), and a windowed planner must look that far ahead
// plus one period's arc, re-planning as the window moves; planning the whole curve once costs
// what the table in README.md says and keeps step() to O(1) work.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "nurbs/arc_bound.hpp"
#include "nurbs/arc_correction.hpp"
#include "nurbs/arc_screen.hpp"
#include "nurbs/evaluate.hpp"
#include "nurbs/feed_profile.hpp"
#include "nurbs/interpolator.hpp"
#include "nurbs/knot_span.hpp"
#include "nurbs/nurbs_curve.hpp"
#include "nurbs/span_polynomials.hpp"

namespace nurbs {

/// Feed-limit samples per period's arc at V_max (the planner's resolution along the curve),
/// and the most samples of one curve (beyond it the spacing grows).
inline constexpr double kLookaheadSamplesPerPeriod = 8;
inline constexpr double kLookaheadMaxSamples = 1 << 21;

template <class Scalar>
class LookaheadInterpolator final : public Interpolator<Scalar> {
 public:
  static constexpr const char* kName = "lookahead";

  /// Plans the motion (allocates; throws std::invalid_argument for bad settings).
  LookaheadInterpolator(const NurbsCurve<Scalar>& curve, const InterpolationSettings<Scalar>& s)
      : curve_(&curve), polynomials_(curve), screen_(curve), settings_(s) {
    validate(s);
    const FeedLimits<Scalar> limits{s.feed, s.chord_tolerance, s.period, s.normal_accel};
    Scalar length(0);
    const auto& U = curve.knots();
    for (std::size_t span = curve.degree(); span <= curve.n(); ++span)
      if (U[span + 1] > U[span])
        length += arc_length_gauss_legendre(polynomials_, U, curve.n(), span, U[span], U[span + 1]);
    using std::max;
    const Scalar spacing =
        max(s.feed * s.period / Scalar(kLookaheadSamplesPerPeriod), length / Scalar(kLookaheadMaxSamples));
    samples_ = sample_feed_limit(curve, limits, spacing);
    // A curve of no length (every span stationary) has nothing to plan: one period ends it.
    if (samples_.size() >= 2)
      profile_ = plan_feed_profile(widen_feed_limit(samples_, s.period),
                                   MotionLimits<Scalar>{s.max_accel, s.max_jerk, s.start_feed, s.end_feed});
    reset();
  }

  void reset() noexcept override {
    u_ = curve_->u_begin();
    span_ = find_span(curve_->knots(), curve_->degree(), u_);
    s_ = Scalar(0);
    k_ = 0;
    phase_ = 0;
    sample_ = 0;
    finished_ = false;
    at_.d = derivatives_in_span<2>(*curve_, u_, span_);
    at_.g = local_geometry(at_.d);  // the arc screen's |C'(u_k)|
  }

  Period<Scalar> step() noexcept override {
    Period<Scalar> out;
    out.u_start = u_;
    if (finished_) {
      mark_finished(out, at_.d[0]);
      return out;
    }
    const Scalar t_next = Scalar(k_ + 1) * settings_.period;
    const Scalar u_end = curve_->u_end();
    Scalar u_next = u_end;
    Scalar s_next = profile_.length;
    // Past the plan's end a tool held back by the arc bound (s_ follows it) goes on at V T, not in
    // one jump; otherwise the plan's last period leaves at most V T.
    const bool behind = !(t_next < profile_.duration) &&
                        profile_.length - s_ > Scalar(kMaxPeriodArcFactor) * settings_.feed * settings_.period;
    if (t_next < profile_.duration || behind) {
      // The plan's s never decreases and never exceeds V_max per period; where its pieces
      // join, s rounds at ~1e-16 of its value, so both are enforced here (nurbs-stress's
      // strictly increasing u, run on lookahead in ci/test).
      using std::max;
      using std::min;
      s_next = behind ? profile_.length : max(profile_s(t_next), s_);
      const Scalar arc = min(s_next - s_, settings_.feed * settings_.period);
      Scalar du(0);
      if (arc > Scalar(0)) {
        const Scalar rest = u_end - u_;
        du = predicted_u(s_next) - u_;
        if (!(du > Scalar(0)) || !(du < rest)) du = rest * Scalar(0.5);
        du = correct_step_to_arc(polynomials_, screen_, curve_->knots(), curve_->degree(), curve_->n(), u_, span_,
                                 at_.g.speed, du, arc, out.flags);
      }
      u_next = u_ + du;
      // A period of no arc (at rest, or below the resolution of s) still moves u by one ulp.
      using std::abs;
      if (!(u_next > u_)) u_next = u_ + std::numeric_limits<Scalar>::epsilon() * (abs(u_) + Scalar(1));
      if (!(u_next < u_end)) u_next = u_end;
      // A step whose arc bound is over kMaxPeriodArcFactor x its planned arc is halved until within
      // (flagged); the plan's s then follows the tool (ArcBound.NoPeriodCutsTheCurlOffTheCurve).
      const Scalar longest = Scalar(kMaxPeriodArcFactor) * arc;
      const std::size_t end_span = find_span(curve_->knots(), curve_->degree(), u_next, span_);
      if (arc > Scalar(0) && !screen_.within(span_, end_span, at_.g.speed, u_next - u_, longest) &&
          arc_bound<EdgeNorm::kL1>(u_next) > longest) {
        const Scalar bounded = bounded_step(u_next, longest);
        if (bounded != u_next) {
          out.flags |= kFlagStepBounded;
          u_next = bounded;
          bool resolved = true;
          s_next = s_ + arc_length_resolved(polynomials_, curve_->knots(), curve_->n(), span_, u_, u_next, resolved);
        }
      }
      if (behind && u_next == u_end) s_next = profile_.length;
    }
    if (u_next == u_end) {
      finished_ = true;
      out.status = StepStatus::kLast;
      s_next = profile_.length;
    }
    span_ = find_span(curve_->knots(), curve_->degree(), u_next, span_);
    if (finished_) {
      at_.d = derivatives_in_span<2>(*curve_, u_next, span_);
    } else {
      polynomials_.point(u_next, span_, at_);
    }
    out.u_end = u_next;
    out.position = at_.d[0];
    using std::max;
    using std::min;
    out.feed = max(min((s_next - s_) / settings_.period, settings_.feed), Scalar(0));  // this period's mean feed
    u_ = u_next;
    s_ = s_next;
    ++k_;
    return out;
  }

  Scalar u() const noexcept override { return u_; }
  bool finished() const noexcept override { return finished_; }
  const char* name() const noexcept override { return kName; }

  /// The plan: phases, machining time, critical points.
  const FeedProfile<Scalar>& profile() const noexcept { return profile_; }
  /// The feed limit the plan was made under (before widening over a period's step).
  const std::vector<FeedSample<Scalar>>& samples() const noexcept { return samples_; }

 private:
  static void validate(const InterpolationSettings<Scalar>& s) {
    validate_settings(s, true);
    using std::isfinite;
    auto check = [](const Scalar& v, bool ok, const char* name, const char* rule) {
      if (!isfinite(v) || !ok)
        throw std::invalid_argument(std::string(name) + " must be " + rule + " (got " +
                                    std::to_string(static_cast<double>(v)) + ")");
    };
    check(s.max_accel, s.max_accel > Scalar(0), "acceleration", "a finite number > 0 mm/s^2");
    check(s.max_jerk, s.max_jerk > Scalar(0), "jerk", "a finite number > 0 mm/s^3");
    check(s.normal_accel, s.normal_accel >= Scalar(0), "normal acceleration", "a finite number >= 0 mm/s^2");
    check(s.start_feed, s.start_feed >= Scalar(0) && s.start_feed <= s.feed, "start feed", "in [0, feed] mm/s");
    check(s.end_feed, s.end_feed >= Scalar(0) && s.end_feed <= s.feed, "end feed", "in [0, feed] mm/s");
  }

  /// The arc bound of the step from u_ to u, mm (arc_bound.hpp).
  template <EdgeNorm Norm>
  Scalar arc_bound(const Scalar& u) const noexcept {
    return arc_upper_bound<Norm>(polynomials_, curve_->knots(), curve_->n(), span_, u_, u);
  }

  /// u_next, or where its Euclidean bound and its resolved arc (arc_length_resolved: the bound
  /// over-states a light weight's piece by far, and a plan held back falls behind its time law)
  /// are over `longest`, halved towards u_ until within (kMaxStepHalvings at most; the
  /// resolution of u stops it too).
  NURBS_COLD Scalar bounded_step(Scalar u_next, const Scalar& longest) const noexcept {
    auto over = [&](const Scalar& u) {
      if (!(arc_bound<EdgeNorm::kEuclidean>(u) > longest)) return false;
      bool resolved = true;
      return arc_length_resolved(polynomials_, curve_->knots(), curve_->n(), span_, u_, u, resolved) > longest;
    };
    for (int i = 0; i < kMaxStepHalvings && over(u_next); ++i) {
      const Scalar half = u_ + (u_next - u_) * Scalar(0.5);
      if (!(half > u_ && half < u_next)) break;
      u_next = half;
    }
    return u_next;
  }

  /// s(t) of the plan; t only grows between resets, so the phase cursor only moves forward.
  Scalar profile_s(const Scalar& t) noexcept {
    const auto& ph = profile_.phases;
    if (ph.empty()) return Scalar(0);
    while (phase_ + 1 < ph.size() && !(t < ph[phase_].t0 + ph[phase_].duration)) ++phase_;
    const ProfilePhase<Scalar>& p = ph[phase_];
    using std::max;
    using std::min;
    return p.s_at(min(max(t - p.t0, Scalar(0)), p.duration));
  }

  /// u at arc length s, interpolated linearly between the planner's samples.
  Scalar predicted_u(const Scalar& s) noexcept {
    if (samples_.size() < 2) return curve_->u_end();
    const std::size_t last = samples_.size() - 1;
    while (sample_ + 1 < last && samples_[sample_ + 1].s < s) ++sample_;
    const FeedSample<Scalar>& a = samples_[sample_];
    const FeedSample<Scalar>& b = samples_[sample_ + 1];
    const Scalar f = (s - a.s) / (b.s - a.s);
    return a.u + (b.u - a.u) * f;
  }

  const NurbsCurve<Scalar>* curve_;
  SpanPolynomials<Scalar> polynomials_;
  ArcScreen<Scalar> screen_;
  InterpolationSettings<Scalar> settings_;
  std::vector<FeedSample<Scalar>> samples_;
  FeedProfile<Scalar> profile_;
  Scalar u_{0}, s_{0};
  std::size_t span_{0}, k_{0}, phase_{0}, sample_{0};
  SpanPoint<Scalar> at_;
  bool finished_{false};
};

}  // namespace nurbs
