#pragma once
// The machinery all variants share: state, end of curve, degenerate points. A variant is a
// Rule (rule.hpp): feed() and increment() plan the period, an optional refine() improves
// an ordinary period through the Planner; everything else is here, once.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "nurbs/arc_bound.hpp"
#include "nurbs/arc_correction.hpp"
#include "nurbs/arc_screen.hpp"
#include "nurbs/evaluate.hpp"
#include "nurbs/inline.hpp"
#include "nurbs/interpolator.hpp"
#include "nurbs/knot_span.hpp"
#include "nurbs/nurbs_curve.hpp"
#include "nurbs/parameter_update.hpp"
#include "nurbs/span_polynomials.hpp"

namespace nurbs {

/// Largest leftover, as a fraction of the last step, merged into it at the end of the curve.
inline constexpr double kTailMerge = 1e-9;

/// Parts a bounded step's polygon is split into per refinement (two rounds at most: 4, then 16).
inline constexpr int kBoundRefinement = 4;

template <class Scalar, class Rule>
class BasicInterpolator final : public Interpolator<Scalar> {
 public:
  /// The curve must outlive the interpolator (it is referenced, not copied).
  BasicInterpolator(const NurbsCurve<Scalar>& curve, const InterpolationSettings<Scalar>& settings)
      : curve_(&curve), polynomials_(curve), screen_(curve), settings_(settings), rule_(settings) {
    validate_settings(settings, Rule::kNeedsChordTolerance);
    using std::abs;
    using std::max;
    // Steps landing this close to u_end finish the curve instead of leaving a tail of a few
    // ulps for an extra, near-zero-length period.
    const Scalar scale = max(abs(curve.u_end()), curve.u_end() - curve.u_begin());
    end_snap_ = Scalar(8) * std::numeric_limits<Scalar>::epsilon() * scale;
    longest_per_feed_ = Scalar(kMaxPeriodArcFactor) * settings.period;  // in the batched kernel's order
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
    // (near |C'| = 0) or a re-planned feed would undo what the safeguard bounded.
    if (correctable(flags)) rule_.refine(Planner{*this, flags}, g, feed, du);

    Scalar u_next = u_ + du;
    const Scalar u_end = curve_->u_end();
    // A step below the resolution of u rounds back to u and the period would stand still
    // for ever: move by one ulp (StressRegression.StepBelowTheResolutionOfUStillAdvances).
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
    const std::size_t start_span = span_;
    move_to(u_next);
    // Where |C'| varies by orders within one step (a heavy weight, a curl, a curve doubling
    // back) the local update misjudges its arc: a step whose arc bound exceeds
    // kMaxPeriodArcFactor V_k T is shortened until within (ArcBound.NoPeriodCutsTheCurlOffTheCurve,
    // StressRegression.AHeavyWeightDoesNotLetAPeriodJump). The screen (arc_screen.hpp) clears
    // the ordinary period; the polygon runs where it trips. A NaN is the verifier's to report.
    const Scalar longest = feed * longest_per_feed_;
    if (!screen_.within(start_span, span_, g.speed, u_next - u_, longest)) {
      u_next = bounded_step(start_span, u_next, longest, flags);
      if (!finished_) out.status = StepStatus::kFull;
    }
    u_ = u_next;

    out.u_end = u_next;
    out.position = at_.d[0];
    out.feed = feed;
    out.flags = flags;
    return out;
  }

  /// Calls f(pointer, bytes) for every memory block a period reads: this object, the span
  /// polynomials, the arc screen, the knots (for cache-state benchmarks).
  template <class F>
  void for_each_buffer(F&& f) const {
    f(static_cast<const void*>(this), sizeof(*this));
    polynomials_.for_each_buffer(f);
    screen_.for_each_buffer(f);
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
  const ArcScreen<Scalar>& screen() const noexcept { return screen_; }
  bool stationary_span(std::size_t span) const noexcept { return stationary_span_[span] != 0; }

  /// What a Rule's refine() may ask of the period being planned.
  class Planner {
   public:
    Planner(const BasicInterpolator& interp, std::uint32_t& flags) noexcept : interp_(interp), flags_(flags) {}
    /// u_k, the parameter at the period's start.
    const Scalar& u() const noexcept { return interp_.u_; }
    const Scalar& u_end() const noexcept { return interp_.curve_->u_end(); }
    const InterpolationSettings<Scalar>& settings() const noexcept { return interp_.settings_; }
    /// The local geometry at u (u_k <= u <= u_end), by the span polynomials.
    LocalGeometry<Scalar> geometry_at(const Scalar& u) const noexcept {
      const auto& c = *interp_.curve_;
      return local_geometry(interp_.polynomials_.derivatives(u, find_span(c.knots(), c.degree(), u, interp_.span_)));
    }
    /// du passed through the degenerate-speed and series-limit safeguards for this feed.
    Scalar safeguarded(const Scalar& du, const Scalar& feed, std::uint32_t& flags) const noexcept {
      return interp_.safeguarded_increment(du, feed, flags);
    }
    /// Whether a period with these flags may be refined (no safeguard but the series limit).
    static constexpr bool correctable(std::uint32_t flags) noexcept { return BasicInterpolator::correctable(flags); }
    /// du corrected by Newton on the step's arc length so that it covers feed T (arc_correction.hpp);
    /// the period's flags get kFlagArcUnresolved where it cannot.
    Scalar arc_corrected(const Scalar& du, const Scalar& feed) const noexcept {
      return interp_.arc_corrected(du, feed, flags_);
    }

   private:
    const BasicInterpolator& interp_;
    std::uint32_t& flags_;
  };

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
    // Eq. 10 is du = (V T / |C'|)(1 - y), y = V T <C',C''> / (2 |C'|^3); where y -> 1 the
    // step shrinks by a constant factor each period and the tool creeps. Past y = 1/2 the
    // series is outside its range and the arc model it inverts is solved instead:
    // du = (V T / |C'|) 2 / (1 + sqrt(1 + 4 y)), above eq. 10 for every y > 0
    // (StressRegression.Taylor2DoesNotCreepWhereItsSecondOrderTermNearsTheFirst).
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

  /// Evaluates the state at u_next. Ordinary periods use the span polynomials (Estrin) and
  /// the next period's geometry with them; the last one evaluates by A2.3 so it lands on
  /// exactly the C(u_end) that nurbs::point gives.
  NURBS_ALWAYS_INLINE void move_to(const Scalar& u_next) noexcept {
    span_ = find_span(curve_->knots(), curve_->degree(), u_next, span_);
    if (finished_) {
      set_point(derivatives_in_span<2>(*curve_, u_next, span_));
    } else {
      polynomials_.point(u_next, span_, at_);
    }
  }

  /// The arc bound of the step from u_ (in span `start_span`) to u, mm (arc_bound.hpp).
  template <EdgeNorm Norm>
  NURBS_ALWAYS_INLINE Scalar arc_bound(std::size_t start_span, const Scalar& u) const noexcept {
    return arc_upper_bound<Norm>(polynomials_, curve_->knots(), curve_->n(), start_span, u_, u);
  }

  /// The Euclidean bound, over kBoundRefinement^k equal parts of the step (k <= 2) while it is
  /// over `longest`: a light weight's far control point stretches one polygon far beyond its
  /// curve, and the parts' polygons close in on the arc.
  Scalar refined_arc_bound(std::size_t start_span, const Scalar& u, const Scalar& longest) const noexcept {
    Scalar bound = arc_bound<EdgeNorm::kEuclidean>(start_span, u);
    const auto& U = curve_->knots();
    for (int parts = kBoundRefinement; bound > longest && parts <= kBoundRefinement * kBoundRefinement;
         parts *= kBoundRefinement) {
      bound = Scalar(0);
      Scalar lo = u_;
      std::size_t span = start_span;
      for (int k = 1; k <= parts; ++k) {
        const Scalar hi = k == parts ? u : u_ + (u - u_) * Scalar(k) / Scalar(parts);
        bound += arc_upper_bound<EdgeNorm::kEuclidean>(polynomials_, U, curve_->n(), span, lo, hi);
        lo = hi;
        span = find_span(U, curve_->degree(), lo, span);
      }
    }
    return bound;
  }

  /// u_next, or where the screen tripped and the L1 and Euclidean polygons are over `longest`
  /// (2 V_k T), u_next moved back towards u_: halved until the bound is within; then, where the
  /// halving fell below V_k T (the step's motion crowded at its far end, as before a heavy
  /// weight), bisected between the last two steps until the bound is between V_k T and
  /// `longest`, so that periods do not halve one after another while the tool creeps towards a
  /// point (StressRegression.ABoundedStepCoversItsFeedWhereTheMotionCrowdsAtItsEnd). Stops at
  /// the resolution of u or after kMaxStepHalvings bounds in each phase; leaves the state at the
  /// step's end.
  NURBS_COLD Scalar bounded_step(const std::size_t start_span, const Scalar u_next, const Scalar longest,
                                 std::uint32_t& flags) noexcept {
    if (!(arc_bound<EdgeNorm::kL1>(start_span, u_next) > longest)) return u_next;
    if (!(refined_arc_bound(start_span, u_next, longest) > longest)) return u_next;
    flags |= kFlagStepBounded;
    const bool was_last = finished_;
    Scalar too_long = u_next, within = u_next;
    bool found = false;
    for (int i = 0; i < kMaxStepHalvings && !found; ++i) {
      const Scalar half = u_ + (too_long - u_) * Scalar(0.5);
      if (!(half > u_ && half < too_long)) {  // one ulp of u already covers more: nothing shorter exists
        flags |= kFlagParameterResolution;
        break;
      }
      if (refined_arc_bound(start_span, half, longest) > longest)
        too_long = half;
      else
        within = half, found = true;
    }
    if (!found) within = too_long;
    const Scalar nominal = longest / Scalar(kMaxPeriodArcFactor);  // V_k T
    Scalar arc = found ? refined_arc_bound(start_span, within, nominal) : nominal;
    for (int i = 0; i < kMaxStepHalvings && arc < nominal; ++i) {
      const Scalar mid = within + (too_long - within) * Scalar(0.5);
      if (!(mid > within && mid < too_long)) break;
      const Scalar arc_mid = refined_arc_bound(start_span, mid, nominal);
      if (arc_mid > longest)
        too_long = mid;
      else
        within = mid, arc = arc_mid;
    }
    finished_ = was_last && within == u_next;
    move_to(within);
    return within;
  }

  /// The next representable parameter above u (one unit in the last place).
  static Scalar next_up(const Scalar& u) noexcept {
    using std::abs;
    using std::max;
    Scalar step = std::numeric_limits<Scalar>::epsilon() * max(abs(u), std::numeric_limits<Scalar>::min());
    Scalar next = u + step;
    while (!(next > u)) next = u + (step += step);  // at most a couple of rounds
    return next;
  }

  /// Newton on the step's arc length (arc_correction.hpp), for the rules that refine by it.
  Scalar arc_corrected(const Scalar& du, const Scalar& feed, std::uint32_t& flags) const noexcept {
    return correct_step_to_arc(polynomials_, screen_, curve_->knots(), curve_->degree(), curve_->n(), u_, span_,
                               at_.g.speed, du, feed * settings_.period, flags);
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
    const auto p = static_cast<std::size_t>(curve_->degree());
    stationary_span_.assign(curve_->n() + 1, 0);
    for (std::size_t span = p; span <= curve_->n(); ++span) stationary_span_[span] = is_stationary_span(*curve_, span);
  }

  const NurbsCurve<Scalar>* curve_;
  SpanPolynomials<Scalar> polynomials_;
  ArcScreen<Scalar> screen_;
  InterpolationSettings<Scalar> settings_;
  Rule rule_;
  Scalar end_snap_{0};
  Scalar longest_per_feed_{0};  ///< kMaxPeriodArcFactor T, s: the longest arc per mm/s of feed
  Scalar u_{0};
  std::size_t span_{0};
  SpanPoint<Scalar> at_;  ///< C, C', C'' at u_ and their local geometry
  bool finished_{false};
  std::vector<unsigned char> stationary_span_;
};

}  // namespace nurbs
