// One battery of properties, stamped out for every variant over every fixture curve
// (STYLE.md habit 3): the run ends exactly at u_end, u strictly grows, nothing is NaN,
// the feed never exceeds the command, the per-period call never allocates, and reset()
// replays the same run.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <tuple>

#include <boost/multiprecision/cpp_bin_float.hpp>

#include "allocation_counter.hpp"
#include "fixture_curves.hpp"
#include "nurbs/variants.hpp"

namespace {

using nurbs::Variant;

struct Fixture {
  const char* name;
  std::function<nurbs::NurbsCurve<double>()> make;
};

const Fixture kFixtures[] = {
    {"line", fixtures::line<double>},
    {"quarter_circle", fixtures::quarter_circle<double>},
    {"near_cusp", fixtures::near_cusp<double>},
    {"cusp", fixtures::cusp<double>},
    {"repeated_knots", fixtures::repeated_knots<double>},
    {"stationary_span", fixtures::stationary_span<double>},
    {"random_1", [] { return fixtures::random_curve<double>(1); }},
    {"random_2", [] { return fixtures::random_curve<double>(2); }},
    {"random_3", [] { return fixtures::random_curve<double>(3); }},
};

double polygon_length(const nurbs::NurbsCurve<double>& c) {
  double L = 0;
  const auto& P = c.control_points();
  for (std::size_t i = 1; i < P.size(); ++i) L += nurbs::norm(P[i] - P[i - 1]);
  return L;
}

template <class S>
bool finite(const nurbs::Vec3<S>& v) {
  return std::isfinite(static_cast<double>(v.x)) && std::isfinite(static_cast<double>(v.y)) &&
         std::isfinite(static_cast<double>(v.z));
}

class Battery : public ::testing::TestWithParam<std::tuple<Variant, int, double>> {};

TEST_P(Battery, RunsCleanlyToTheExactEnd) {
  const auto [variant, fixture_index, feed] = GetParam();
  const Fixture& fx = kFixtures[fixture_index];
  const auto curve = fx.make();
  nurbs::InterpolationSettings<double> s{feed, 1e-3, 1e-3};
  auto interp = nurbs::make_interpolator(variant, curve, s);

  // Enough periods for the polygon (longer than the curve) at the lowest feed the
  // chord-limited floor allows.
  const double min_feed = nurbs::variant_needs_chord_tolerance(variant) ? feed * nurbs::kMinFeedFraction : feed;
  const std::size_t bound = static_cast<std::size_t>(polygon_length(curve) / (min_feed * s.period)) + 10;

  std::vector<nurbs::Period<double>> periods;
  periods.reserve(bound + 1);
  const std::size_t allocations_before = nurbs_testing::thread_allocations();
  while (!interp->finished() && periods.size() <= bound) periods.push_back(interp->step());
  const std::size_t allocations = nurbs_testing::thread_allocations() - allocations_before;

  ASSERT_TRUE(interp->finished()) << fx.name << ": no end after " << bound << " periods (stall)";
  EXPECT_EQ(allocations, 0u) << fx.name << ": the per-period call allocated";
  double u_prev = curve.u_begin();
  for (std::size_t k = 0; k < periods.size(); ++k) {
    const auto& p = periods[k];
    ASSERT_TRUE(finite(p.position) && std::isfinite(p.feed) && std::isfinite(p.u_end)) << fx.name << " period " << k;
    ASSERT_EQ(p.u_start, u_prev) << fx.name << " period " << k;
    ASSERT_GT(p.u_end, p.u_start) << fx.name << " period " << k << ": u did not grow";
    ASSERT_LE(p.u_end, curve.u_end()) << fx.name << " period " << k << ": overshoot";
    ASSERT_LE(p.feed, feed) << fx.name << " period " << k;
    ASSERT_GT(p.feed, 0.0) << fx.name << " period " << k;
    ASSERT_EQ(p.status, k + 1 == periods.size() ? nurbs::StepStatus::kLast : nurbs::StepStatus::kFull)
        << fx.name << " period " << k;
    u_prev = p.u_end;
  }
  const auto& last = periods.back();
  EXPECT_EQ(last.u_end, curve.u_end());
  const auto end_point = nurbs::point(curve, curve.u_end());
  EXPECT_EQ(last.position.x, end_point.x);
  EXPECT_EQ(last.position.y, end_point.y);
  EXPECT_EQ(last.position.z, end_point.z);

  // After the end: no motion, no allocation, a stable status.
  const auto after = interp->step();
  EXPECT_EQ(after.status, nurbs::StepStatus::kFinished);
  EXPECT_EQ(after.u_end, curve.u_end());
  EXPECT_EQ(after.position.x, end_point.x);

  // reset() replays the identical run.
  interp->reset();
  for (std::size_t k = 0; k < periods.size(); ++k) {
    const auto p = interp->step();
    ASSERT_EQ(p.u_end, periods[k].u_end) << fx.name << " replay period " << k;
  }
  EXPECT_TRUE(interp->finished());
}

INSTANTIATE_TEST_SUITE_P(AllVariantsAllFixtures, Battery,
                         ::testing::Combine(::testing::ValuesIn(nurbs::kAllVariants),
                                            ::testing::Range(0, static_cast<int>(std::size(kFixtures))),
                                            ::testing::Values(30.0, 200.0)),
                         [](const auto& info) {
                           std::string v = nurbs::variant_name(std::get<0>(info.param));
                           for (auto& ch : v)
                             if (ch == '-') ch = '_';
                           return v + "_" + kFixtures[std::get<1>(info.param)].name + "_" +
                                  std::to_string(static_cast<int>(std::get<2>(info.param)));
                         });

TEST(Interpolators, LineIsCutIntoExactlyEqualSteps) {
  // 130 mm at 100 mm/s and 1 ms: 1300 periods of 0.1 mm; the last lands on the end (its
  // rounding tail merged, not left as a 1301st period of 1e-12 mm).
  const auto curve = fixtures::line<double>();
  for (Variant v : nurbs::kAllVariants) {
    auto interp = nurbs::make_interpolator(v, curve, nurbs::InterpolationSettings<double>{100.0, 1e-3, 1e-3});
    std::size_t n = 0;
    nurbs::Vec3<double> prev = nurbs::point(curve, 0.0);
    while (!interp->finished()) {
      const auto p = interp->step();
      // The last period also carries the merged rounding tail (at most kTailMerge of a step).
      const double tol = p.status == nurbs::StepStatus::kLast ? 1e-12 + 0.1 * nurbs::kTailMerge : 1e-12;
      EXPECT_NEAR(nurbs::norm(p.position - prev), 0.1, tol) << nurbs::variant_name(v) << " period " << n;
      prev = p.position;
      ++n;
    }
    EXPECT_EQ(n, 1300u) << nurbs::variant_name(v);
  }
}

TEST(Interpolators, StationarySpanIsSkippedWithinOnePeriod) {
  const auto curve = fixtures::stationary_span<double>();
  auto interp = nurbs::make_interpolator(Variant::kTaylor2, curve, nurbs::InterpolationSettings<double>{50.0, 1e-3, 0});
  std::uint32_t flags = 0;
  std::size_t n = 0;
  while (!interp->finished()) {
    const auto p = interp->step();
    flags |= p.flags;
    // No period stands still: the stationary parameter range costs no time.
    if (p.status == nurbs::StepStatus::kFull) {
      EXPECT_GT(p.u_end - p.u_start, 1e-9);
    }
    ++n;
  }
  EXPECT_TRUE(flags & nurbs::kFlagSkippedStationarySpan);
  EXPECT_LT(n, 2000u);
}

TEST(Interpolators, CuspIsCrossedWithoutNaNOrStall) {
  // C'(0.5) = 0 exactly when the run lands there; start a run right at the cusp by
  // splitting the curve's domain is not possible, so probe the safeguard directly too.
  const auto curve = fixtures::cusp<double>();
  const auto d = nurbs::derivatives<2>(curve, 0.5);
  EXPECT_LT(nurbs::norm(d[1]), 1e-12);  // the fixture really is a cusp
  for (Variant v : nurbs::kAllVariants) {
    auto interp = nurbs::make_interpolator(v, curve, nurbs::InterpolationSettings<double>{100.0, 1e-3, 1e-3});
    std::size_t n = 0;
    double max_jump = 0;
    nurbs::Vec3<double> prev = nurbs::point(curve, 0.0);
    while (!interp->finished() && n < 100000) {
      const auto p = interp->step();
      max_jump = std::max(max_jump, nurbs::norm(p.position - prev));
      prev = p.position;
      ++n;
    }
    EXPECT_TRUE(interp->finished()) << nurbs::variant_name(v);
    // Near the cusp the second-order cap holds each chord near V T = 0.1 mm.
    EXPECT_LT(max_jump, 0.2) << nurbs::variant_name(v);
  }
}

TEST(Interpolators, ChordLimitedFeedFollowsEquation17) {
  // On the quarter circle rho = 10 mm everywhere. rho_c = V^2 T^2 / (8 e) with V = 400,
  // T = 1 ms, e = 1 um gives rho_c = 20 mm, so V = 400 sqrt(10/20) = 282.84 mm/s.
  const auto curve = fixtures::quarter_circle<double>();
  auto interp =
      nurbs::make_interpolator(Variant::kChordLimited, curve, nurbs::InterpolationSettings<double>{400.0, 1e-3, 1e-3});
  const auto p = interp->step();
  EXPECT_NEAR(p.feed, 400.0 * std::sqrt(0.5), 1e-9);
  // Below rho_c's threshold the command stands: e = 1 mm gives rho_c = 0.02 mm < 10 mm.
  auto relaxed =
      nurbs::make_interpolator(Variant::kChordLimited, curve, nurbs::InterpolationSettings<double>{400.0, 1e-3, 1.0});
  EXPECT_EQ(relaxed->step().feed, 400.0);
}

TEST(Interpolators, BadSettingsAreRejectedAtConstruction) {
  const auto curve = fixtures::line<double>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (auto s :
       {nurbs::InterpolationSettings<double>{0.0, 1e-3, 0}, nurbs::InterpolationSettings<double>{-5.0, 1e-3, 0},
        nurbs::InterpolationSettings<double>{nan, 1e-3, 0}, nurbs::InterpolationSettings<double>{10.0, 0.0, 0},
        nurbs::InterpolationSettings<double>{10.0, -1e-3, 0}, nurbs::InterpolationSettings<double>{10.0, nan, 0}})
    EXPECT_THROW(nurbs::make_interpolator(Variant::kTaylor2, curve, s), std::invalid_argument);
  EXPECT_THROW(
      nurbs::make_interpolator(Variant::kChordLimited, curve, nurbs::InterpolationSettings<double>{10.0, 1e-3, 0}),
      std::invalid_argument);
  EXPECT_NO_THROW(
      nurbs::make_interpolator(Variant::kTaylor2, curve, nurbs::InterpolationSettings<double>{10.0, 1e-3, 0}));
}

TEST(Interpolators, VariantNamesRoundTrip) {
  for (Variant v : nurbs::kAllVariants) EXPECT_EQ(nurbs::parse_variant(nurbs::variant_name(v)), v);
  EXPECT_FALSE(nurbs::parse_variant("taylor3").has_value());
  EXPECT_FALSE(nurbs::parse_variant("").has_value());
}

TEST(Interpolators, FloatAndMultiprecisionInstantiate) {
  // The same interpolator in float ends exactly at the float curve's end.
  const auto cf = fixtures::random_curve<float>(2);
  auto f =
      nurbs::make_interpolator(Variant::kChordLimited, cf, nurbs::InterpolationSettings<float>{100.f, 1e-3f, 1e-3f});
  std::size_t n = 0;
  while (!f->finished() && n < 100000) {
    const auto p = f->step();
    ASSERT_TRUE(finite(p.position));
    ++n;
  }
  EXPECT_TRUE(f->finished());
  EXPECT_EQ(f->u(), cf.u_end());
}

TEST(Interpolators, MultiprecisionRunTracksTheDoubleRun) {
  // The 50-digit instantiation runs the same rule; the double run may differ from it only
  // by rounding, step for step.
  using Mp = boost::multiprecision::cpp_bin_float_50;
  const auto cd = fixtures::quarter_circle<double>();
  const auto cm = fixtures::quarter_circle<Mp>();
  auto d =
      nurbs::make_interpolator(Variant::kChordLimited, cd, nurbs::InterpolationSettings<double>{400.0, 1e-3, 1e-3});
  auto m = nurbs::make_interpolator(Variant::kChordLimited, cm,
                                    nurbs::InterpolationSettings<Mp>{Mp(400), Mp("0.001"), Mp("0.001")});
  std::size_t n = 0;
  const std::size_t allocations_before = nurbs_testing::thread_allocations();
  double worst = 0;
  while (!d->finished() && !m->finished()) {
    const auto pd = d->step();
    const auto pm = m->step();
    worst = std::max(worst, std::abs(pd.u_end - static_cast<double>(pm.u_end)));
    ++n;
  }
  EXPECT_EQ(nurbs_testing::thread_allocations(), allocations_before) << "cpp_bin_float_50 steps allocated";
  EXPECT_TRUE(d->finished() && m->finished()) << "runs of different length";
  EXPECT_LT(worst, 1e-13) << "after " << n << " periods";
  EXPECT_GT(n, 50u);
}

}  // namespace
