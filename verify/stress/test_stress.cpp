// The stress suite's generator and the regressions it found.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "allocation_counter.hpp"
#include "nurbs/batched.hpp"
#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/reference_curve.hpp"
#include "stress.hpp"

namespace {

using nurbs_stress::check_case;
using nurbs_stress::make_case;

std::vector<nurbs::Variant> all() {
  std::vector<nurbs::Variant> v(nurbs::kAllVariants.begin(), nurbs::kAllVariants.end());
  v.push_back(nurbs::Variant::kLookahead);
  return v;
}

std::string failures_of(const nurbs_stress::StressCase& c, const std::vector<nurbs::Variant>& variants = all()) {
  std::string out;
  for (const auto& f : check_case(c, variants, true, &nurbs_testing::thread_allocations))
    out += f.variant + ": " + f.what + "\n";
  return out;
}

std::vector<std::array<double, 3>> points_of(const nurbs_stress::StressCase& c) {
  std::vector<std::array<double, 3>> points;
  for (const auto& p : c.curve.control_points) points.push_back({p.x, p.y, p.z});
  return points;
}

/// A case's curve in the core and in the 50-digit reference, with its run settings.
struct Replayed {
  explicit Replayed(const nurbs_stress::StressCase& c)
      : curve(c.curve.degree, c.curve.knots, c.curve.control_points, c.curve.weights),
        settings{c.feed_mm_s, c.period_s, c.chord_tol_mm},
        reference(c.curve.degree, c.curve.knots, points_of(c), c.curve.weights) {}
  /// The period's true arc length, mm.
  double arc(const nurbs::Period<double>& p) const {
    using nurbs_verify::Real;
    return static_cast<double>(nurbs_verify::arc_length(reference, Real(p.u_start), Real(p.u_end)).length);
  }
  nurbs::NurbsCurve<double> curve;
  nurbs::InterpolationSettings<double> settings;
  nurbs_verify::ReferenceCurve reference;
};

// Pins kFlagParameterResolution: a step below the resolution of u still advances.
TEST(StressRegression, StepBelowTheResolutionOfUStillAdvances) {
  for (std::uint64_t index : {399u, 600u, 649u, 2224u, 2342u, 2622u, 4087u, 5027u, 5814u}) {
    const auto c = make_case(1, index);
    EXPECT_EQ(failures_of(c), "") << nurbs_stress::describe(c);
  }
}

// A period that skips stationary spans and then moves one ulp past the knot where the curve
// resumes (weight 2.6e8 there: that ulp covers 0.076 mm, 9.8 V T) is a one-ulp step: nothing
// between its ends was a double (found by CI's commit seed, 325337363 case 1242).
TEST(StressRegression, AStandstillThenOneUlpIsOneUlp) { EXPECT_EQ(failures_of(make_case(325337363, 1242)), ""); }

// Pins the bracketed Newton of arc_correction.hpp across spans whose |C'| differs by 1e4.
TEST(StressRegression, ArcCorrectionAcrossSpansOfVeryDifferentSpeedKeepsTheFeed) {
  const auto c = make_case(2, 2823);
  EXPECT_EQ(failures_of(c), "") << nurbs_stress::describe(c);
}

// Pins kFlagSeriesLimit: eq. 10 past half its first-order step is replaced by the root.
TEST(StressRegression, Taylor2DoesNotCreepWhereItsSecondOrderTermNearsTheFirst) {
  const auto c = make_case(2, 10439);
  EXPECT_EQ(failures_of(c), "") << nurbs_stress::describe(c);
  const Replayed r(c);
  auto taylor2 = nurbs::make_interpolator(nurbs::Variant::kTaylor2, r.curve, r.settings);
  int periods = 0, limited = 0;
  while (!taylor2->finished() && periods < 1000) {
    limited += (taylor2->step().flags & nurbs::kFlagSeriesLimit) != 0;
    ++periods;
  }
  EXPECT_GT(limited, 0);
  EXPECT_LT(periods, 40);  // 0.248 mm of control polygon at 11 um a period: 22.5 periods at most
}

// Pins bounded_step's second phase: on these curves (e.g. case 24700, degree 1, last weight 490) each
// step's motion crowds at its far end, and a step halved only until within 2 V T would be half the last.
TEST(StressRegression, ABoundedStepCoversItsFeedWhereTheMotionCrowdsAtItsEnd) {
  for (std::uint64_t index : {18194u, 24700u, 42577u})
    EXPECT_EQ(failures_of(make_case(7, index), {nurbs::Variant::kTaylor1, nurbs::Variant::kTaylor2,
                                                nurbs::Variant::kChordLimited, nurbs::Variant::kTaylor2Accel}),
              "")
        << "seed 7 case " << index;
}

// Pins the stationary span's constant polynomial: a run of equal points holding a heavy weight,
// whose Taylor coefficients cancel to a position off the point, and a period's chord with it.
TEST(StressRegression, AStationarySpanBesideAHeavyWeightIsItsPointExactly) {
  for (std::uint64_t index : {263165u, 623286u})
    EXPECT_EQ(failures_of(make_case(7, index)), "") << "seed 7 case " << index;
}

/// The longest period's 50-digit arc over its V_k T in a whole run of `variant`; `bounded` counts
/// the periods the arc bound shortened.
double worst_arc_per_feed_period(nurbs::Variant variant, const nurbs::NurbsCurve<double>& curve,
                                 const nurbs_verify::ReferenceCurve& reference,
                                 const nurbs::InterpolationSettings<double>& settings, int& bounded) {
  auto run = nurbs::make_interpolator(variant, curve, settings);
  int periods = 0;
  double worst = 0;
  while (!run->finished() && periods < 100000) {
    const auto p = run->step();
    ++periods;
    bounded += (p.flags & nurbs::kFlagStepBounded) != 0;
    using nurbs_verify::Real;
    const double arc = static_cast<double>(nurbs_verify::arc_length(reference, Real(p.u_start), Real(p.u_end)).length);
    worst = std::max(worst, arc / (p.feed * settings.period));
  }
  EXPECT_TRUE(run->finished()) << nurbs::variant_name(variant);
  return worst;
}

/// The batched lanes follow the scalar chord-limited period for period, to the same end.
void expect_lanes_follow_chord_limited(const nurbs::NurbsCurve<double>& curve,
                                       const nurbs::InterpolationSettings<double>& settings) {
  nurbs::BatchedChordLimited batch({{&curve, settings}});
  auto scalar = nurbs::make_interpolator(nurbs::Variant::kChordLimited, curve, settings);
  for (int k = 0; k < 100000 && !scalar->finished(); ++k) {
    batch.step();
    const auto s = scalar->step();
    ASSERT_EQ(batch.period(0).u_end, s.u_end) << "period " << k;
  }
  EXPECT_TRUE(batch.finished());
}

/// The issue's curl: a run of equal control points, then weights of 0.15 and 9.0, where the curve
/// loops inside one 0.2 mm period; the step's chord (0.395 mm) was under 2 V T, its arc 1.308 mm.
nurbs_io::CurveData curl_in_one_period() {
  nurbs_io::CurveData d;
  d.name = "curl-in-one-period";
  d.units = "mm";
  d.degree = 2;
  d.knots = {0.0,
             0.0,
             0.0,
             0.007084607962751011,
             0.1544639637093853,
             0.15931642051267925,
             0.23036174427690626,
             0.25081174954148255,
             0.3220858353187509,
             0.6686523557051949,
             0.7199775789942204,
             0.8867437588691455,
             1.0,
             1.0,
             1.0};
  const double points[12][3] = {{0.26687972336870774, -0.13213171429682047, 0.2007540474859836},
                                {0.28425264155954305, 0.1441409393298094, -0.1331046184934062},
                                {-0.15771454875800697, 0.322705027971886, 0.0},
                                {-0.2609049457904414, 0.3518578229623342, -0.09006750881906511},
                                {0.20625645572052587, -0.23513416778452653, -0.21220451451945396},
                                {-0.2137510328613508, -0.29107130059150893, -0.06263535660119426},
                                {-0.3595393496427666, -0.2389128094285941, -0.2735594811520105},
                                {-0.3595393496427666, -0.2389128094285941, -0.2735594811520105},
                                {-0.10738029938222698, -0.3077946818063698, -0.2377560767686568},
                                {-0.2411017349145685, -0.32888620273312946, -0.0},
                                {0.10393853699737632, 0.24565215101584967, 0.0},
                                {-0.10109912529457651, -0.35905286061739766, -0.0}};
  for (const auto& q : points) d.control_points.emplace_back(q[0], q[1], q[2]);
  d.weights = {
      0.665436576364629,   3.1962642895252946, 17.724687178726878,  1.0, 0.041512014640841984, 0.349014329148134,
      0.05098769791374861, 9.014339274618013,  0.14765464687606136, 1.0, 1.2878288349599472,   1.0};
  return d;
}

// Pins kMaxPeriodArcFactor and the arc bound: no period's 50-digit arc on the curl is over
// 2 V_k T (lookahead: its planned arc), and the batched lanes follow chord-limited.
TEST(ArcBound, NoPeriodCutsTheCurlOffTheCurve) {
  const nurbs_io::CurveData d = curl_in_one_period();
  const nurbs::NurbsCurve<double> curve(d.degree, d.knots, d.control_points, d.weights);
  std::vector<std::array<double, 3>> points;
  for (const auto& q : d.control_points) points.push_back({q.x, q.y, q.z});
  const nurbs_verify::ReferenceCurve reference(d.degree, d.knots, points, d.weights);
  nurbs::InterpolationSettings<double> settings{200, 0.001, 0.0005};
  settings.max_accel = 1e5;
  settings.max_jerk = 1e8;
  for (auto variant : all()) {
    int bounded = 0;
    const double worst = worst_arc_per_feed_period(variant, curve, reference, settings, bounded);
    EXPECT_LE(worst, nurbs::kMaxPeriodArcFactor) << nurbs::variant_name(variant);
    if (variant == nurbs::Variant::kTaylor2) {
      EXPECT_GT(bounded, 0);  // the bound acted: eq. 10 alone still jumps
    }
  }
  expect_lanes_follow_chord_limited(curve, settings);
}

// Pins the stress bracket's widest-first halving (CertifiedArcBracket::against): a period whose motion
// lies in a sliver of u (a span 4.5e-6 wide beside a stationary one) is still decided.
TEST(StressRegression, TheArcBracketFindsTheSliverOfUThatHoldsTheMotion) {
  for (std::uint64_t index : {24588u, 171023u, 175242u, 185168u})
    EXPECT_EQ(failures_of(nurbs_stress::make_curl_case(1, index)), "") << "seed 1 curl companion " << index;
}

TEST(Stress, CurlCompanionsDrawTheirClass) {
  std::set<int> degrees;
  int with_runs = 0;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const auto c = nurbs_stress::make_curl_case(5, i);
    degrees.insert(c.curve.degree);
    ASSERT_LE(c.curve.control_points.size(), static_cast<std::size_t>(nurbs_stress::kCurlMaxPoints));
    for (double w : c.curve.weights) {
      ASSERT_GE(w, nurbs_stress::kCurlWeightMin * (1 - 1e-12));
      ASSERT_LE(w, nurbs_stress::kCurlWeightMax * (1 + 1e-12));
    }
    const double periods = c.polygon_length_mm / (c.feed_mm_s * c.period_s);
    ASSERT_GE(periods, 0.5 * (1 - 1e-9));
    ASSERT_LE(periods, 50 * (1 + 1e-9));
    bool run = false;
    for (std::size_t k = 1; k < c.curve.control_points.size(); ++k)
      run = run || nurbs::norm(c.curve.control_points[k] - c.curve.control_points[k - 1]) == 0;
    with_runs += run;
    ASSERT_EQ(nurbs_io::curve_to_json(c.curve), nurbs_io::curve_to_json(nurbs_stress::make_curl_case(5, i).curve));
  }
  EXPECT_EQ(degrees, (std::set<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_GT(with_runs, 2000 / 2);  // a run in 30 % of draws per point: most curves have one
}

// Pins the arc corrector's bisection where C' = 0 at a step's end (a run of equal points): the
// corrected steps hold their arc and lookahead follows its plan.
TEST(StressRegression, ALookaheadStepEndingOnAStationarySpanHoldsItsArc) {
  for (std::uint64_t index : {59066u, 65865u, 111484u, 112584u, 121356u, 131151u})
    EXPECT_EQ(failures_of(nurbs_stress::make_curl_case(1, index), {nurbs::Variant::kLookahead}), "")
        << "seed 1 curl companion " << index;
  const auto c = nurbs_stress::make_curl_case(1, 59066);
  const Replayed r(c);
  auto settings = r.settings;
  settings.max_accel = c.max_accel;
  settings.max_jerk = c.max_jerk;
  settings.normal_accel = c.normal_accel;
  settings.start_feed = c.start_feed;
  settings.end_feed = c.end_feed;
  auto run = nurbs::make_interpolator(nurbs::Variant::kLookahead, r.curve, settings);
  std::uint32_t flags = 0;
  for (int k = 0; k < 1000 && !run->finished(); ++k) flags |= run->step().flags;
  EXPECT_EQ(flags & (nurbs::kFlagArcUnresolved | nurbs::kFlagStepBounded), 0u);
}

// Pins kMaxPeriodArcFactor: the paper's curve (Table 1) with its middle weight 1e4, where |C'|
// varies by orders within one step. The last period of taylor2 covered 20 mm (203 V T) before the
// bound; the batched lanes hand such a period to the scalar code.
TEST(StressRegression, AHeavyWeightDoesNotLetAPeriodJump) {
  const std::vector<double> knots{0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1};
  const std::vector<std::array<double, 3>> points{{10, 0, 0}, {20, 22, 0}, {12, 8, 0}, {10, 20, 0},
                                                  {8, 8, 0},  {0, 22, 0},  {10, 0, 0}};
  const std::vector<double> weights{1, 1, 1, 1e4, 1, 1, 1};
  std::vector<nurbs::Vec3<double>> core_points;
  for (const auto& p : points) core_points.emplace_back(p[0], p[1], p[2]);
  const nurbs::NurbsCurve<double> curve(3, knots, core_points, weights);
  const nurbs_verify::ReferenceCurve reference(3, knots, points, weights);
  const nurbs::InterpolationSettings<double> settings{100, 0.001, 0.001};
  for (auto variant : {nurbs::Variant::kTaylor2, nurbs::Variant::kChordLimited, nurbs::Variant::kPredictorCorrector,
                       nurbs::Variant::kChordExact}) {
    int bounded = 0;
    const double worst = worst_arc_per_feed_period(variant, curve, reference, settings, bounded);
    if (variant == nurbs::Variant::kTaylor2) {
      EXPECT_GT(bounded, 0);  // the others' feed and arc corrections hold
    }
    EXPECT_LE(worst, nurbs::kMaxPeriodArcFactor * 1.05) << nurbs::variant_name(variant);
  }
  // The batched lanes follow the scalar chord-limited period for period.
  expect_lanes_follow_chord_limited(curve, settings);
}

// Pins the reference quadrature's stop at its 50-digit noise floor (the same case as above).
TEST(StressRegression, ReferenceArcLengthStopsAtItsNoiseFloorAndResolvesTheNearPole) {
  const auto c = make_case(2, 10439);
  const nurbs_verify::ReferenceCurve ref(c.curve.degree, c.curve.knots, points_of(c), c.curve.weights);
  using nurbs_verify::Real;
  const Real a(c.curve.knots.front()), b = a + (Real(c.curve.knots.back()) - a) / 100, mid = (a + b) / 2;
  const auto whole = nurbs_verify::arc_length(ref, a, b);
  const auto left = nurbs_verify::arc_length(ref, a, mid), right = nurbs_verify::arc_length(ref, mid, b);
  EXPECT_LT(whole.pieces, 2000);
  EXPECT_LT(whole.error_estimate, whole.length * Real("1e-35"));  // was 4e-23 of it, at depth 20
  EXPECT_LT(abs(whole.length - (left.length + right.length)), whole.length * Real("1e-35"));
}

// Pins the arc corrector's convergence test (kArcTrustedResidual).
TEST(StressRegression, ArcCorrectorConvergesWhereTheArcLiesInASliverAtTheStepsEnd) {
  const auto c = make_case(7, 1018073);
  EXPECT_EQ(failures_of(c), "") << nurbs_stress::describe(c);
  const Replayed r(c);
  for (auto variant : {nurbs::Variant::kPredictorCorrector, nurbs::Variant::kChordExact}) {
    auto run = nurbs::make_interpolator(variant, r.curve, r.settings);
    int periods = 0;
    double worst = 0;  // |arc / (V_k T) - 1| over the full, unflagged periods, arc from the reference
    while (!run->finished() && periods < 1000) {
      const auto p = run->step();
      ++periods;
      if (p.status != nurbs::StepStatus::kFull || p.flags != nurbs::kFlagNone) continue;
      worst = std::max(worst, std::abs(r.arc(p) / (p.feed * c.period_s) - 1));
    }
    EXPECT_LT(periods, 30) << nurbs::variant_name(variant);  // was 139 for chord-exact
    // Was ~1 (arcs of 1e-19 mm planned as 1e-3 mm); what is left, 7e-5, is the corrector's
    // 5-point Gauss-Legendre on a span whose |C'| rises 300-fold.
    EXPECT_LT(worst, 1e-3) << nurbs::variant_name(variant);
  }
}

// Pins the chord as the arc's lower bound and chord-exact's cusp-branch bound (kDegenerateEndSpeed).
TEST(StressRegression, StepsIntoAnEndWhereCPrimeVanishesAfterASpeedPeakKeepTheirArcAndFeed) {
  const auto c = make_case(7, 3032228);
  EXPECT_EQ(failures_of(c), "") << nurbs_stress::describe(c);
  const Replayed r(c);
  for (auto variant : {nurbs::Variant::kPredictorCorrector, nurbs::Variant::kChordExact}) {
    auto run = nurbs::make_interpolator(variant, r.curve, r.settings);
    int periods = 0, at_floor = 0;
    double longest = 0;  // max arc / (V_k T), arc from the reference
    while (!run->finished() && periods < 2000) {
      const auto p = run->step();
      ++periods;
      at_floor += p.feed <= c.feed_mm_s * nurbs::kMinFeedFraction;
      longest = std::max(longest, r.arc(p) / (p.feed * c.period_s));
    }
    EXPECT_LT(periods, 20) << nurbs::variant_name(variant);  // 10; chord-exact took 1,338
    EXPECT_EQ(at_floor, 0) << nurbs::variant_name(variant);  // chord-exact had 1,328
    // 1.0001 where the chord stands in for the quadrature (the arc bends 8 /mm at its peak).
    EXPECT_LT(longest, 1 + 1e-3) << nurbs::variant_name(variant);  // predictor-corrector had 1.82
  }
}

TEST(Stress, CasesReplayFromSeedAndIndexAlone) {
  const auto a = make_case(7, 12345), b = make_case(7, 12345), other = make_case(7, 12346);
  EXPECT_EQ(a.curve.knots, b.curve.knots);
  EXPECT_EQ(a.curve.weights, b.curve.weights);
  ASSERT_EQ(a.curve.control_points.size(), b.curve.control_points.size());
  for (std::size_t i = 0; i < a.curve.control_points.size(); ++i)
    EXPECT_EQ(a.curve.control_points[i].x, b.curve.control_points[i].x);
  EXPECT_EQ(a.feed_mm_s, b.feed_mm_s);
  EXPECT_NE(a.feed_mm_s, other.feed_mm_s);
}

TEST(Stress, GeneratorCoversTheRangesOfTheIssue) {
  std::set<int> degrees;
  double w_min = 1, w_max = 1, f_min = 1e9, f_max = 0, t_min = 1, t_max = 0, e_min = 1, e_max = 0;
  int planar = 0, spatial = 0, repeated = 0, back = 0, stationary = 0, multiple = 0;
  for (std::uint64_t i = 0; i < 3000; ++i) {
    const auto c = make_case(1, i);
    degrees.insert(c.curve.degree);
    for (double w : c.curve.weights) w_min = std::min(w_min, w), w_max = std::max(w_max, w);
    f_min = std::min(f_min, c.feed_mm_s), f_max = std::max(f_max, c.feed_mm_s);
    t_min = std::min(t_min, c.period_s), t_max = std::max(t_max, c.period_s);
    e_min = std::min(e_min, c.chord_tol_mm), e_max = std::max(e_max, c.chord_tol_mm);
    (c.curve.planar ? planar : spatial)++;
    repeated += c.degeneracies.find("repeated point") != std::string::npos;
    back += c.degeneracies.find("doubles back") != std::string::npos;
    stationary += c.degeneracies.find("stationary run") != std::string::npos;
    multiple += c.degeneracies.find("knot multiplicity") != std::string::npos;
  }
  EXPECT_EQ(degrees, (std::set<int>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_LT(w_min, 2e-3);
  EXPECT_GT(w_max, 5e2);
  EXPECT_GE(f_min, 1.0);
  EXPECT_LE(f_max, 1000.0);
  EXPECT_GE(t_min, 31.25e-6);
  EXPECT_LE(t_max, 4e-3);
  EXPECT_LT(e_min, 2e-4);
  EXPECT_GT(e_max, 5e-2);
  EXPECT_GT(planar, 1000);
  EXPECT_GT(spatial, 1000);
  EXPECT_GT(repeated, 300);
  EXPECT_GT(back, 100);
  EXPECT_GT(stationary, 100);
  EXPECT_GT(multiple, 100);
}

TEST(Stress, TwoHundredCasesKeepEveryInvariant) {
  // lookahead (whose planning dominates under the sanitizers and qemu) on every fifth case;
  // ci/test runs 10^4 more through nurbs-stress, lookahead on every one.
  const std::vector<nurbs::Variant> fixed(nurbs::kAllVariants.begin(), nurbs::kAllVariants.end());
  for (std::uint64_t i = 0; i < 200; ++i) {
    const auto c = make_case(3, i);
    EXPECT_EQ(failures_of(c, i % 5 == 0 ? all() : fixed), "") << nurbs_stress::describe(c);
  }
}

}  // namespace
