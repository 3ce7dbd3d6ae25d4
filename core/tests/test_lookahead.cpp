// The jerk-limited planner (s_curve.hpp, feed_profile.hpp) against closed forms, and the
// lookahead interpolator's contract: bounded motion, exact arcs, exact end, no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "feed_samples.hpp"
#include "fixture_curves.hpp"
#include "nurbs/feed_profile.hpp"
#include "nurbs/lookahead.hpp"
#include "nurbs/variants.hpp"

namespace {

using fixtures::constant_limit;
using fixtures::Samples;

TEST(SCurve, LongChangeHoldsTheAccelerationAndCoversTheMeanFeedTimesItsDuration) {
  // 0 -> 100 mm/s at A = 2000, J = 50000: dv = 100 >= A^2/J = 80, so ramps of A/J = 0.04 s
  // and a hold of dv/A - A/J = 0.01 s; 0.09 s in all, at a mean feed of 50 mm/s: 4.5 mm.
  const auto c = nurbs::s_curve(0.0, 100.0, 2000.0, 50000.0);
  EXPECT_DOUBLE_EQ(c.ramp, 0.04);
  EXPECT_NEAR(c.hold, 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(c.peak_accel, 2000.0);
  EXPECT_NEAR(c.duration, 0.09, 1e-15);
  EXPECT_NEAR(c.distance, 4.5, 1e-13);
}

TEST(SCurve, ShortChangeNeverReachesTheAccelerationBound) {
  // dv = 20 < 80: a triangle of jerk, ramps of sqrt(dv/J) = 0.02 s, peak sqrt(dv J) = 1000.
  const auto c = nurbs::s_curve(50.0, 30.0, 2000.0, 50000.0);
  EXPECT_NEAR(c.ramp, 0.02, 1e-15);
  EXPECT_EQ(c.hold, 0.0);
  EXPECT_NEAR(c.peak_accel, 1000.0, 1e-10);
  EXPECT_NEAR(c.distance, 40.0 * 0.04, 1e-13);
}

TEST(SCurve, ReachInvertsTheDistance) {
  const double w = nurbs::s_curve_reach(10.0, 3.0, 2000.0, 50000.0, 1000.0);
  EXPECT_NEAR(nurbs::s_curve(10.0, w, 2000.0, 50000.0).distance, 3.0, 1e-12);
  EXPECT_EQ(nurbs::s_curve_reach(10.0, 1e6, 2000.0, 50000.0, 100.0), 100.0);  // capped
}

// Integrates the plan's phases and returns the largest |a|, |jerk| and the feed at the
// end; checks continuity of s, v and a at every join.
struct Integrated {
  double accel_max = 0, jerk_max = 0, v_end = 0, s_end = 0, join_gap = 0;
};
Integrated integrate(const nurbs::FeedProfile<double>& plan) {
  Integrated r;
  for (std::size_t i = 0; i < plan.phases.size(); ++i) {
    const auto& p = plan.phases[i];
    r.jerk_max = std::max(r.jerk_max, std::abs(p.jerk));
    r.accel_max = std::max({r.accel_max, std::abs(p.a0), std::abs(p.a_at(p.duration))});
    if (i + 1 < plan.phases.size()) {
      const auto& q = plan.phases[i + 1];
      r.join_gap = std::max({r.join_gap, std::abs(q.t0 - (p.t0 + p.duration)), std::abs(q.s0 - p.s_at(p.duration)),
                             std::abs(q.v0 - p.v_at(p.duration)), std::abs(q.a0 - p.a_at(p.duration)) / 1000});
    }
  }
  const auto& last = plan.phases.back();
  r.v_end = last.v_at(last.duration);
  r.s_end = last.s_at(last.duration);
  return r;
}

TEST(FeedProfile, RestToRestOnAConstantLimitIsTheSevenPhaseProfile) {
  // 100 mm at V = 100, A = 2000, J = 50000 from and to rest: two S-curves of 0.09 s and
  // 4.5 mm each and a cruise of 91 mm at 100 mm/s: T = 0.18 + 0.91 = 1.09 s.
  const auto plan = nurbs::plan_feed_profile(constant_limit(100, 0.01, 100), {2000.0, 50000.0, 0.0, 0.0});
  EXPECT_NEAR(plan.duration, 1.09, 1e-12);
  EXPECT_EQ(plan.rounds, 1);
  const Integrated r = integrate(plan);
  EXPECT_LE(r.accel_max, 2000.0 * (1 + 1e-12));
  EXPECT_LE(r.jerk_max, 50000.0 * (1 + 1e-12));
  EXPECT_NEAR(r.v_end, 0.0, 1e-9);
  EXPECT_NEAR(r.s_end, 100.0, 1e-9);
  EXPECT_LT(r.join_gap, 1e-9);
}

TEST(FeedProfile, DipIsMetAtItsLimitAndTheBoundIsNeverBeaten) {
  // A 10 mm/s dip in the middle of 100 mm/s: the profile is at or below the limit at every
  // sample, comes down to the dip exactly, and takes longer than the time-optimal bound.
  Samples s = constant_limit(100, 0.05, 100);
  for (std::size_t i = 990; i <= 1010; ++i) s[i].limit = 10 + std::abs(static_cast<double>(i) - 1000.0);
  const nurbs::MotionLimits<double> m{2000.0, 50000.0, 0.0, 0.0};
  const auto plan = nurbs::plan_feed_profile(s, m);
  std::size_t cursor = 0;
  double v_dip = 1e9;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double v = nurbs::detail::feed_at_arc(plan.phases, cursor, s[i].s);
    EXPECT_LE(v, s[i].limit * (1 + 1e-9) + 1e-9) << "sample " << i;
    if (i == 1000) v_dip = v;
  }
  EXPECT_NEAR(v_dip, 10.0, 1e-6);
  const double bound = nurbs::time_optimal_bound(s, 2000.0, 0.0, 0.0);
  EXPECT_GT(plan.duration, bound);
  EXPECT_LT(plan.duration, 1.3 * bound);
  const Integrated r = integrate(plan);
  EXPECT_LE(r.accel_max, 2000.0 * (1 + 1e-12));
  EXPECT_LE(r.jerk_max, 50000.0 * (1 + 1e-12));
}

TEST(FeedProfile, BumpyLimitBetweenMinimaIsRefinedUntilMet) {
  // A limit that rises slowly after a dip (a ramp of 1 mm/s per mm): the S-curve up from
  // the dip would overshoot it, so the planner adds critical points (more than one round).
  Samples s = constant_limit(60, 0.05, 100);
  for (auto& x : s) x.limit = std::min(100.0, 5.0 + std::abs(x.s - 30.0));
  const auto plan = nurbs::plan_feed_profile(s, {2000.0, 50000.0, 0.0, 0.0});
  EXPECT_GT(plan.rounds, 1);
  std::size_t cursor = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    EXPECT_LE(nurbs::detail::feed_at_arc(plan.phases, cursor, s[i].s), s[i].limit * (1 + 1e-9) + 1e-9) << i;
}

TEST(FeedProfile, RejectsBadBounds) {
  const Samples s = constant_limit(10, 1, 100);
  EXPECT_THROW(nurbs::plan_feed_profile(s, {0.0, 50000.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(nurbs::plan_feed_profile(s, {2000.0, -1.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(nurbs::plan_feed_profile(s, {2000.0, 50000.0, std::nan(""), 0.0}), std::invalid_argument);
}

nurbs::InterpolationSettings<double> lookahead_settings() {
  nurbs::InterpolationSettings<double> s{100.0, 1e-3, 1e-3};
  s.max_accel = 2000;
  s.max_jerk = 50000;
  return s;
}

TEST(Lookahead, FollowsItsPlanWithExactArcsAndEndsExactly) {
  // Straight 130 mm line: no chord limit acts, the plan is the seven-phase profile of
  // 130 mm (1.39 s); every period's arc (here |delta C|, a line) is s(t_k+1) - s(t_k).
  const auto curve = fixtures::line<double>();
  nurbs::LookaheadInterpolator<double> run(curve, lookahead_settings());
  EXPECT_NEAR(run.profile().duration, 1.39, 1e-9);
  std::vector<double> arc;
  arc.reserve(2000);
  nurbs::Vec3<double> prev = nurbs::point(curve, curve.u_begin());
  const std::size_t before = nurbs_testing::thread_allocations();
  nurbs::Period<double> p;
  while (!run.finished()) {
    p = run.step();
    arc.push_back(nurbs::norm(p.position - prev));
    prev = p.position;
  }
  EXPECT_EQ(nurbs_testing::thread_allocations(), before);
  EXPECT_EQ(p.status, nurbs::StepStatus::kLast);
  EXPECT_EQ(p.u_end, curve.u_end());
  EXPECT_EQ(arc.size(), 1390u);
  double a_max = 0, j_max = 0, v_max = 0;
  for (std::size_t k = 0; k + 1 < arc.size(); ++k) {
    v_max = std::max(v_max, arc[k] / 1e-3);
    if (k >= 1) a_max = std::max(a_max, std::abs(arc[k] - arc[k - 1]) / 1e-6);
    if (k >= 2) j_max = std::max(j_max, std::abs(arc[k] - 2 * arc[k - 1] + arc[k - 2]) / 1e-9);
  }
  EXPECT_LE(v_max, 100.0 * (1 + 1e-9));
  EXPECT_GT(v_max, 99.99);
  EXPECT_LE(a_max, 2000.0 * (1 + 1e-6));
  EXPECT_GT(a_max, 1990.0);
  EXPECT_LE(j_max, 50000.0 * (1 + 1e-4));
  // Reset replays the same run.
  run.reset();
  EXPECT_EQ(run.step().u_end > curve.u_begin(), true);
}

TEST(Lookahead, StopsAtACuspAndStillReachesTheEnd) {
  // At the cusp |C'| = 0: the limit is 0 there and the tool comes to rest before going on.
  const auto curve = fixtures::cusp<double>();
  nurbs::LookaheadInterpolator<double> run(curve, lookahead_settings());
  double u_prev = curve.u_begin(), v_near_cusp = 1e9;
  std::size_t periods = 0;
  while (!run.finished() && periods < 100000) {
    const auto p = run.step();
    ASSERT_GT(p.u_end, u_prev);
    if (std::abs(p.u_end - 0.5) < 0.01) v_near_cusp = std::min(v_near_cusp, p.feed);
    u_prev = p.u_end;
    ++periods;
  }
  EXPECT_TRUE(run.finished());
  EXPECT_LT(v_near_cusp, 1.0);
}

// A degree-5 line whose first seven points coincide, the fifth of weight 5e6 (nurbs-stress
// --seed 20292194 --case 1523): |C'| is concentrated where a step's five Gauss-Legendre nodes
// miss it. The samples carry the curve's arc (they carried 15 % of it), and the run keeps to its
// plan (it took 185,724 periods at 1e-5 mm/s, then 85 % of the curve in its last).
/// The curve's arc, 5-point Gauss-Legendre over 2^16 pieces a span: the reference.
double arc_in_pieces(const nurbs::NurbsCurve<double>& curve) {
  const nurbs::SpanPolynomials<double> poly(curve);
  const auto& U = curve.knots();
  double arc = 0;
  for (std::size_t span = static_cast<std::size_t>(curve.degree()); span <= curve.n(); ++span)
    for (int i = 0; i < (1 << 16) && U[span + 1] > U[span]; ++i) {
      const double h = (U[span + 1] - U[span]) / (1 << 16);
      arc += nurbs::arc_length_gauss_legendre(poly, U, curve.n(), span, U[span] + i * h, U[span] + (i + 1) * h);
    }
  return arc;
}

TEST(Lookahead, AHeavyWeightOnAStationaryRunIsPlannedOnItsArc) {
  const double a = 8.672137029778963, b = 9.082097309652664;
  const nurbs::Vec3<double> P{-0.0019206670392199815, -0.0004255306541476322, 0.0007112504054034861};
  const nurbs::Vec3<double> Q{-0.0018994270932373564, -0.000943044094047637, 0.00029229457927188265};
  const nurbs::NurbsCurve<double> curve(5, {a, a, a, a, a, a, 8.831987859994117, 8.834657053345206, b, b, b, b, b, b},
                                        {P, P, P, P, P, P, P, Q}, {1, 1, 1, 1, 4982922.860539448, 1, 1, 1});
  const double arc = arc_in_pieces(curve);
  EXPECT_NEAR(arc, 6.6618e-4, 1e-8);
  nurbs::InterpolationSettings<double> s{367.592, 0.000246937, 2.08856e-05};
  s.max_accel = 20283429.48, s.max_jerk = 111922244265.6, s.normal_accel = 6512.946;
  const auto samples = nurbs::sample_feed_limit(curve, {s.feed, s.chord_tolerance, s.period, s.normal_accel}, 1e-6);
  EXPECT_NEAR(samples.back().s, arc, 1e-6 * arc);
  nurbs::LookaheadInterpolator<double> run(curve, s);
  nurbs::Vec3<double> prev = nurbs::point(curve, curve.u_begin());
  double longest_chord = 0;
  std::size_t periods = 0;
  while (!run.finished() && periods < 200000) {
    const auto p = run.step();
    longest_chord = std::max(longest_chord, nurbs::norm(p.position - prev));
    prev = p.position;
    ++periods;
  }
  EXPECT_LT(periods, 100u);
  EXPECT_LT(longest_chord, 3 * s.feed * s.period);
}

TEST(Lookahead, ASpeedVaryingWhereTheCurveBarelyMovesLeavesTheBudgetToItsArc) {
  // nurbs-stress --seed 499965743 --case 3725: a degree-7 line whose first eleven points
  // coincide, one of weight 6.2e9. |C'| varies by orders over a stretch of 1e-18 mm at the
  // start of its last span, and the curve's 2.67 um lie near its end.
  const double a = -4.5287291544105042, b = 12.439270610862438;
  const nurbs::Vec3<double> P{-0.0025513742228668698, 0.001509273497834519, 0.0016254226455627268};
  const nurbs::Vec3<double> Q{-0.0034840378602974398, 0.00098086017257937859, 0.0040682024742059722};
  std::vector<double> knots(8, a);
  for (double k : {-4.4303195988482855, -4.4152593698894531, -4.2601069779102207, -4.2581010986840591})
    knots.push_back(k);
  knots.insert(knots.end(), 8, b);
  std::vector<nurbs::Vec3<double>> points(11, P);
  points.push_back(Q);
  const nurbs::NurbsCurve<double> curve(
      7, knots, points,
      {3.6426762950404252, 8.0656966971692547, 0.25414284197689269, 0.45155325106635297, 15.64016856893601,
       0.0033201166367435443, 6195457983.5590248, 29.535672601120122, 0.017625825864885883, 596.00307194380594,
       0.0044903623769856757, 0.010402560126877659});
  const double arc = arc_in_pieces(curve);
  EXPECT_GT(arc, nurbs::norm(Q - P));
  nurbs::InterpolationSettings<double> s{1.2583, 2.29173e-3, 2.37547e-3};
  s.max_accel = 270.07272578776099, s.max_jerk = 814395.73973883735;
  const auto samples = nurbs::sample_feed_limit(curve, {s.feed, s.chord_tolerance, s.period, s.normal_accel}, 1e-6);
  EXPECT_NEAR(samples.back().s, arc, 1e-5 * arc);  // was 1.09e-5 mm: the budget spent on the start
  nurbs::LookaheadInterpolator<double> run(curve, s);
  std::size_t periods = 0;
  while (!run.finished() && periods < 1000) {
    run.step();
    ++periods;
  }
  EXPECT_LT(periods, 100u);  // was a plan of 2e8 periods at 2e-11 mm/s
}

TEST(Lookahead, NamedOnItsOwnAndNeedsItsBounds) {
  EXPECT_EQ(nurbs::parse_variant("lookahead"), nurbs::Variant::kLookahead);
  EXPECT_TRUE(nurbs::variant_needs_motion_limits(nurbs::Variant::kLookahead));
  for (auto v : nurbs::kAllVariants) EXPECT_NE(v, nurbs::Variant::kLookahead);
  const auto curve = fixtures::quarter_circle<double>();
  auto s = lookahead_settings();
  EXPECT_NO_THROW(nurbs::make_interpolator(nurbs::Variant::kLookahead, curve, s));
  for (auto bad : std::vector<std::function<void(nurbs::InterpolationSettings<double>&)>>{
           [](auto& x) { x.max_accel = 0; }, [](auto& x) { x.max_jerk = std::nan(""); },
           [](auto& x) { x.normal_accel = -1; }, [](auto& x) { x.start_feed = 101; }, [](auto& x) { x.end_feed = -1; },
           [](auto& x) { x.chord_tolerance = 0; }}) {
    auto b = s;
    bad(b);
    EXPECT_THROW(nurbs::make_interpolator(nurbs::Variant::kLookahead, curve, b), std::invalid_argument);
  }
}

}  // namespace

namespace {
TEST(SCurve, ReachIsTheRootOfTheDistanceInBothRegimes) {
  // Below the knee (dv < A^2/J = 80) and above it, from rest and from a feed.
  for (double v : {0.0, 5.0, 60.0})
    for (double d : {1e-4, 0.05, 0.7, 3.0, 40.0}) {
      const double w = nurbs::s_curve_reach(v, d, 2000.0, 50000.0, 1e9);
      // w fits, and 8 ulps more would not: the largest feed that fits, to the resolution
      // of a feed (near v = 60 a distance of 0.1 um is a dv of 3.5e-8 mm/s, 5e6 ulps of w).
      double above = w;
      for (int k = 0; k < 8; ++k) above = std::nextafter(above, 1e300);
      EXPECT_LE(nurbs::s_curve(v, w, 2000.0, 50000.0).distance, d) << v << " " << d;
      EXPECT_GT(nurbs::s_curve(v, above, 2000.0, 50000.0).distance, d) << v << " " << d;
    }
}
}  // namespace
