#pragma once
// The machinery all variants share: state, end of curve, degenerate points. A variant
// supplies a Rule with two static functions, feed() (the V_k of this period) and
// increment() (the parameter step for that feed); everything else is here, once.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "nurbs/arc_correction.hpp"
#include "nurbs/evaluate.hpp"
#include "nurbs/interpolator.hpp"
#include "nurbs/knot_span.hpp"
#include "nurbs/nurbs_curve.hpp"
#include "nurbs/parameter_update.hpp"
#include "nurbs/span_polynomials.hpp"

namespace nurbs {

/// Largest leftover, as a fraction of the last step, merged into it at the end of the curve.
inline constexpr double kTailMerge = 1e-9;

/// chord-exact: re-planning rounds per period, and the share of the curvature-bound feed it
/// plans with (the curvature is sampled at three points of the step, not maximised).
inline constexpr int kLookaheadRounds = 3;
inline constexpr double kLookaheadMargin = 0.98;
/// chord-exact: a step whose end moves slower than this share of its mean speed ends at a
/// point where C' = 0 (or within rounding of one), where the curvature formula is noise.
inline constexpr double kDegenerateEndSpeed = 1e-6;

/// Lowest feed a variant may plan, as a fraction of the commanded feed (chord-limited and
/// its successors). Eq. 17 gives 0 at a cusp (rho = 0), which would stall the tool; the
/// floor keeps it moving and the period says so (kFlagFeedFloor).
inline constexpr double kMinFeedFraction = 1e-3;

template <class Scalar, class Rule>
class BasicInterpolator final : public Interpolator<Scalar> {
 public:
  /// The curve must outlive the interpolator (it is referenced, not copied).
  BasicInterpolator(const NurbsCurve<Scalar>& curve, const InterpolationSettings<Scalar>& settings)
      : curve_(&curve), polynomials_(curve), settings_(settings), rule_(settings) {
    validate_settings(settings, Rule::kNeedsChordTolerance);
    using std::abs;
    using std::max;
    // Steps landing this close to u_end finish the curve instead of leaving a tail of a few
    // ulps for an extra, near-zero-length period.
    const Scalar scale = max(abs(curve.u_end()), curve.u_end() - curve.u_begin());
    end_snap_ = Scalar(8) * std::numeric_limits<Scalar>::epsilon() * scale;
    mark_stationary_spans();
    reset();
  }

  void reset() noexcept override {
    rule_.reset();
    u_ = curve_->u_begin();
    span_ = find_span(curve_->knots(), curve_->degree(), u_);
    set_point(derivatives_in_span<2>(*curve_, u_, span_));
    finished_ = false;
  }

  Period<Scalar> step() noexcept override {
    Period<Scalar> out;
    out.u_start = u_;
    if (finished_) {
      mark_finished(out, at_.d[0]);
      return out;
    }
    std::uint32_t flags = kFlagNone;
    skip_stationary_spans(flags);
    const LocalGeometry<Scalar> g = at_.g;
    Scalar feed = rule_.feed(g, settings_, flags);
    Scalar du = safeguarded_increment(rule_.increment(g, feed, settings_.period), feed, flags);
    // A period shaped by a safeguard keeps its safeguarded step: Newton on the arc length
    // (near |C'| = 0) or a re-planned feed would undo what the safeguard bounded. The series
    // limit only replaces eq. 10's predictor, so the corrector still runs after it.
    if constexpr (Rule::kArcCorrection) {
      if (correctable(flags)) du = arc_corrected(du, feed);
    }
    if constexpr (Rule::kCurvatureLookahead) {
      if (correctable(flags)) look_ahead(g, feed, du);
    }

    Scalar u_next = u_ + du;
    const Scalar u_end = curve_->u_end();
    // Found by nurbs-stress: a step below the resolution of u rounds back to u and the
    // period would stand still (for ever, at the same point). Move by one ulp instead.
    if (!(u_next > u_) && du > Scalar(0)) {
      u_next = next_up(u_);
      flags |= kFlagParameterResolution;
    }
    // A tail shorter than kTailMerge of this step (rounding accumulated over thousands of
    // periods, on a line of exactly N steps) is merged into this period rather than left
    // for an extra, near-zero-length one.
    using std::max;
    const Scalar snap = max(end_snap_, du * Scalar(kTailMerge));
    if (!(u_next < u_end - snap)) {  // also catches a NaN u_next: end, never garbage
      u_next = u_end;
      finished_ = true;
      out.status = StepStatus::kLast;
    }
    span_ = find_span(curve_->knots(), curve_->degree(), u_next, span_);
    // Ordinary periods evaluate the span polynomials (Estrin) and the next period's
    // geometry with them; the last one evaluates by A2.3 so it lands on exactly the
    // C(u_end) that nurbs::point gives.
    if (finished_) {
      set_point(derivatives_in_span<2>(*curve_, u_next, span_));
    } else {
      polynomials_.point(u_next, span_, at_);
    }
    u_ = u_next;

    out.u_end = u_next;
    out.position = at_.d[0];
    out.feed = feed;
    out.flags = flags;
    return out;
  }

  /// Calls f(pointer, bytes) for every memory block a period reads: this object, the span
  /// polynomials, the knots (for cache-state benchmarks).
  template <class F>
  void for_each_buffer(F&& f) const {
    f(static_cast<const void*>(this), sizeof(*this));
    polynomials_.for_each_buffer(f);
    f(static_cast<const void*>(curve_->knots().data()), curve_->knots().size() * sizeof(Scalar));
    f(static_cast<const void*>(stationary_span_.data()), stationary_span_.size());
  }

  /// The whole state between two periods. The batched interpolator runs lanes in SIMD and
  /// hands a lane to this scalar code (state in, step, state out) for the rare periods that
  /// need a safeguard or the end of the curve, so both follow one rule.
  struct State {
    Scalar u;
    std::size_t span;
    Derivatives<2, Scalar> d;  ///< C, C', C'' at u
    LocalGeometry<Scalar> g;   ///< their local geometry, as the next period reads it
    bool finished;
  };
  State state() const noexcept { return {u_, span_, at_.d, at_.g, finished_}; }
  void set_state(const State& s) noexcept {
    u_ = s.u;
    span_ = s.span;
    at_.d = s.d;
    at_.g = s.g;
    finished_ = s.finished;
  }
  const Scalar& end_snap() const noexcept { return end_snap_; }
  const Rule& rule() const noexcept { return rule_; }
  const SpanPolynomials<Scalar>& polynomials() const noexcept { return polynomials_; }
  bool stationary_span(std::size_t span) const noexcept { return stationary_span_[span] != 0; }

  Scalar u() const noexcept override { return u_; }
  bool finished() const noexcept override { return finished_; }
  const char* name() const noexcept override { return Rule::kName; }

 private:
  /// Where |C'| vanishes the first-order step V T / |C'| is unbounded. The step is then
  /// capped by the leading term of the arc length: s ~ |C''| du^2 / 2 gives
  /// du <= sqrt(2 V T / |C''|) (far from degenerate points this bound is larger than the
  /// Taylor step by a factor ~ sqrt(2 rho / (V T)) and never acts); if C'' vanishes too,
  /// s ~ |C'''| du^3 / 6 gives du = cbrt(6 V T / |C'''|).
  Scalar safeguarded_increment(Scalar du, const Scalar& feed, std::uint32_t& flags) const noexcept {
    using std::cbrt;
    using std::isfinite;
    using std::sqrt;
    const Scalar arc = feed * settings_.period;
    const LocalGeometry<Scalar>& g = at_.g;
    // Eq. 10 is du = (V T / |C'|)(1 - y), y = V T <C',C''> / (2 |C'|^3): found by nurbs-stress
    // (seed 2 case 10439, weights 1e-3 next to 1e3), where y -> 1 the step shrinks by a
    // constant factor each period and the tool creeps towards a point for ~90 periods. Past
    // y = 1/2 the series is outside its range; the arc model it inverts is solved instead:
    // du = (V T / |C'|) 2 / (1 + sqrt(1 + 4 y)), which is above eq. 10 for every y > 0.
    // The test costs one multiply and a compare on ordinary periods.
    // The root then meets the degenerate-speed bound below like any step.
    const Scalar first_order = arc * g.inv_speed;
    if (du < Scalar(0.5) * first_order && isfinite(first_order) && first_order > Scalar(0)) {
      const Scalar y = arc * g.second_order * g.speed;
      flags |= kFlagSeriesLimit;
      du = Scalar(2) * first_order / (Scalar(1) + sqrt(Scalar(1) + Scalar(4) * y));
    }
    const bool usable = isfinite(du) && du > Scalar(0);
    const Scalar accel2 = dot(at_.d[2], at_.d[2]);
    // du > sqrt(2 arc / |C''|)  <=>  du^4 |C''|^2 > 4 arc^2: no root on ordinary periods.
    const Scalar du2 = du * du;
    if (usable && !(du2 * du2 * accel2 > Scalar(4) * arc * arc)) return du;
    if (accel2 > Scalar(0)) {
      flags |= kFlagDegenerateSpeed;
      return sqrt(Scalar(2) * arc / sqrt(accel2));
    }
    if (usable) return du;
    flags |= kFlagDegenerateSpeed;
    const Scalar jerk = norm(derivatives_in_span<3>(*curve_, u_, span_)[3]);
    if (jerk > Scalar(0)) return cbrt(Scalar(6) * arc / jerk);
    // C', C'', C''' all zero although the span moves (only possible for p > 3): step to the
    // span's end, a bounded move the next period corrects.
    return curve_->knots()[span_ + 1] - u_;
  }

  static constexpr bool correctable(std::uint32_t flags) noexcept { return (flags & ~kFlagSeriesLimit) == 0; }

  /// The next representable parameter above u (one unit in the last place).
  static Scalar next_up(const Scalar& u) noexcept {
    using std::abs;
    using std::max;
    Scalar step = std::numeric_limits<Scalar>::epsilon() * max(abs(u), std::numeric_limits<Scalar>::min());
    Scalar next = u + step;
    while (!(next > u)) next = u + (step += step);  // at most a couple of rounds
    return next;
  }

  /// predictor-corrector, chord-exact: Newton on the step's arc length (arc_correction.hpp).
  Scalar arc_corrected(const Scalar& du, const Scalar& feed) const noexcept {
    return correct_step_to_arc(polynomials_, curve_->knots(), curve_->degree(), curve_->n(), u_, span_, du,
                               feed * settings_.period);
  }

  /// chord-exact: the chord of an arc of length s whose curvature stays below kappa deviates
  /// from it by at most s^2 kappa / 8 (the circle of curvature kappa is the worst case; eq. 14
  /// is this bound with kappa taken at u_k only). Sample the curvature at the middle and the
  /// end of the coming step too, and where it is larger than at u_k, lower the feed to
  /// V = sqrt(8 e_max / kappa_max) / T and plan the step again (at most kLookaheadRounds).
  void look_ahead(const LocalGeometry<Scalar>& g, Scalar& feed, Scalar& du) const noexcept {
    using std::max;
    using std::sqrt;
    const auto& U = curve_->knots();
    auto geometry = [&](const Scalar& u) {
      return local_geometry(polynomials_.derivatives(u, find_span(U, curve_->degree(), u, span_)));
    };
    auto curvature = [](const LocalGeometry<Scalar>& h) {
      return h.speed2 > Scalar(0) ? h.bend * h.inv_speed2 * h.inv_speed : Scalar(0);
    };
    const Scalar kappa_k = curvature(g);
    const Scalar e = settings_.chord_tolerance, T = settings_.period;
    for (int round = 0; round < kLookaheadRounds; ++round) {
      const Scalar u_end = curve_->u_end();
      const Scalar a = u_ + du < u_end ? u_ + du : u_end;
      // The chord's deviation of a short arc is s^2/8 times its curvature weighted towards
      // the middle (d'' = -kappa with d = 0 at both ends): (k_start + 2 k_mid + k_end) / 4.
      // Where the curvature peaks inside the step the middle's own value is the larger.
      const Scalar kappa_mid = curvature(geometry((u_ + a) * Scalar(0.5)));
      const LocalGeometry<Scalar> at_a = geometry(a);
      // Found by nurbs-stress (seed 7 case 3,032,228): a step ending where C' = 0 (here u_end
      // after a doubled last control point). There the curvature grows like c / sqrt(sigma)
      // (sigma the arc to the point) and the formula returns rounding noise (2e25 /mm), which
      // held the feed at its floor for the last 0.11 mm (630 periods, chord error 1e-11 mm).
      // Such an end (|C'(a)| du below 1e-6 of the step's arc) takes 2 kappa_mid instead: the
      // chord of c / sqrt(sigma) deviates by 0.198 c s^1.5, and (k_start + 4 k_mid) / 4 with
      // k_mid >= c / sqrt(s / 2) gives at least 0.208 c s^1.5.
      const bool degenerate_end = at_a.speed * (a - u_) < Scalar(kDegenerateEndSpeed) * feed * T;
      const Scalar kappa_a = degenerate_end ? Scalar(2) * kappa_mid : curvature(at_a);
      const Scalar kappa = max(kappa_mid, (kappa_k + Scalar(2) * kappa_mid + kappa_a) * Scalar(0.25));
      if (!(kappa > Scalar(0))) return;
      const Scalar allowed = sqrt(Scalar(8) * e / kappa) / T * Scalar(kLookaheadMargin);
      if (!(allowed < feed)) return;
      feed = max(allowed, settings_.feed * Scalar(kMinFeedFraction));
      std::uint32_t flags = kFlagNone;
      du = safeguarded_increment(taylor2_increment(g, feed, T), feed, flags);
      if (correctable(flags)) du = arc_corrected(du, feed);
    }
  }

  /// A span over which the curve stands still (its p+1 control points coincide, e.g.
  /// repeated control points) costs no time: jump over it within this period. Bounded by
  /// the number of spans.
  void skip_stationary_spans(std::uint32_t& flags) noexcept {
    const auto& U = curve_->knots();
    while (span_ < curve_->n() && stationary_span_[span_]) {
      u_ = U[span_ + 1];
      span_ = find_span(U, curve_->degree(), u_, span_);
      set_point(derivatives_in_span<2>(*curve_, u_, span_));
      flags |= kFlagSkippedStationarySpan;
    }
  }

  /// The state's C, C', C'' from an evaluator other than the span polynomials.
  void set_point(const Derivatives<2, Scalar>& d) noexcept {
    at_.d = d;
    at_.g = local_geometry(d);
  }

  /// stationary_span_[i]: span i has all p+1 control points equal, so C is constant on it.
  void mark_stationary_spans() {
    const auto& P = curve_->control_points();
    const auto p = static_cast<std::size_t>(curve_->degree());
    stationary_span_.assign(curve_->n() + 1, 0);
    for (std::size_t span = p; span <= curve_->n(); ++span) {
      bool same = true;
      for (std::size_t i = span - p + 1; i <= span && same; ++i) {
        const auto d = P[i] - P[span - p];
        same = d.x == Scalar(0) && d.y == Scalar(0) && d.z == Scalar(0);
      }
      stationary_span_[span] = same ? 1 : 0;
    }
  }

  const NurbsCurve<Scalar>* curve_;
  SpanPolynomials<Scalar> polynomials_;
  InterpolationSettings<Scalar> settings_;
  Rule rule_;
  Scalar end_snap_{0};
  Scalar u_{0};
  std::size_t span_{0};
  SpanPoint<Scalar> at_;  ///< C, C', C'' at u_ and their local geometry
  bool finished_{false};
  std::vector<unsigned char> stationary_span_;
};

}  // namespace nurbs
