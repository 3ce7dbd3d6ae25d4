// The arc screen (core/include/nurbs/arc_screen.hpp) against the 50-digit reference, which
// shares no code with it: its M2 above |C''| and its speed bound above |C'| on every span of the
// bundled curves and of 10^4 stress curves, and how rarely it leaves a period to the polygon.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "nurbs/arc_screen.hpp"
#include "nurbs/variants.hpp"
#include "nurbs_io/curve_file.hpp"
#include "nurbs_verify/reference_curve.hpp"
#include "stress.hpp"

namespace {

using nurbs_verify::Real;

struct Screened {
  explicit Screened(const nurbs_io::CurveData& d)
      : curve(d.degree, d.knots, d.control_points, d.weights),
        poly(curve),
        screen(curve),
        reference(d.degree, d.knots, points_of(d), d.weights) {}
  static std::vector<std::array<double, 3>> points_of(const nurbs_io::CurveData& d) {
    std::vector<std::array<double, 3>> out;
    for (const auto& p : d.control_points) out.push_back({p.x, p.y, p.z});
    return out;
  }
  nurbs::NurbsCurve<double> curve;
  nurbs::SpanPolynomials<double> poly;
  nurbs::ArcScreen<double> screen;
  nurbs_verify::ReferenceCurve reference;
};

Real norm50(const nurbs_verify::RealVec3& v) {
  using boost::multiprecision::sqrt;
  return sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

/// |C''| in doubles at u (the core's A2.3): only to find where the 50-digit samples go.
double accel(const nurbs::NurbsCurve<double>& c, std::size_t span, double u) {
  return nurbs::norm(nurbs::derivatives_in_span<2>(c, u, span)[2]);
}

struct SpanCheck {
  int spans = 0, samples = 0;
  double worst_ratio = 0;  ///< largest 50-digit |C''| / M2 (the screen holds while below 1)
  double loosest = 0;      ///< largest M2 / max |C''| on a span with |C''| > 0 (how tight it is)
  std::string first_failure;
};

/// Every non-empty span of s: 50-digit |C''| at its ends, its middle and the double samples'
/// maximum (refined by golden section) against M2, and the speed bound |C'(a)| + M2 (b - a)
/// against the 50-digit |C'(b)| for 2 pairs a < b.
void check_spans(const Screened& s, const std::string& name, SpanCheck& out) {
  const auto& U = s.curve.knots();
  for (std::size_t span = static_cast<std::size_t>(s.curve.degree()); span <= s.curve.n(); ++span) {
    if (!(U[span] < U[span + 1])) continue;
    const double m2 = 2 * s.screen.half_bound(span);
    const double lo = U[span], h = U[span + 1] - U[span];
    auto at = [&](double f) { return std::min(lo + h * f, std::nextafter(U[span + 1], lo)); };
    // Densely in doubles, then golden section around the largest sample.
    constexpr int kDense = 64;
    int best = 0;
    double best_value = -1;
    for (int k = 0; k <= kDense; ++k) {
      const double v = accel(s.curve, span, at(double(k) / kDense));
      if (v > best_value) best_value = v, best = k;
    }
    double a = at(std::max(0, best - 1) / double(kDense)), b = at(std::min(kDense, best + 1) / double(kDense));
    for (int i = 0; i < 60 && b - a > 1e-15 * h; ++i) {
      const double x1 = b - 0.618033988749895 * (b - a), x2 = a + 0.618033988749895 * (b - a);
      if (accel(s.curve, span, x1) > accel(s.curve, span, x2))
        b = x2;
      else
        a = x1;
    }
    std::vector<double> where{at(double(best) / kDense), 0.5 * (a + b)};
    for (double f : {0.0, 0.5, 1.0}) where.push_back(at(f));
    double max50 = 0;
    for (double u : where) {
      const double v = static_cast<double>(norm50(s.reference.derivatives(Real(u)).d2));
      max50 = std::max(max50, v);
      ++out.samples;
      if (!(v <= m2) && out.first_failure.empty())
        out.first_failure = name + " span " + std::to_string(span) + " u " + std::to_string(u) + ": |C''| " +
                            std::to_string(v) + " over M2 " + std::to_string(m2);
      if (m2 > 0) out.worst_ratio = std::max(out.worst_ratio, v / m2);
    }
    if (max50 > 0) out.loosest = std::max(out.loosest, m2 / max50);
    // The screen's speed bound itself, |C'(b)| <= |C'(a)| + M2 (b - a).
    for (const auto& [fa, fb] : {std::pair{0.0, 1.0}, {0.3, 0.55}}) {
      const double ua = at(fa), ub = at(fb);
      nurbs_verify::RealVec3 c, da, db;
      s.reference.point_and_tangent(Real(ua), c, da);
      s.reference.point_and_tangent(Real(ub), c, db);
      const Real bound = norm50(da) + Real(m2) * (Real(ub) - Real(ua));
      if (!(norm50(db) <= bound) && out.first_failure.empty())
        out.first_failure = name + " span " + std::to_string(span) + ": |C'(" + std::to_string(ub) +
                            ")| over the screen's speed bound from " + std::to_string(ua);
    }
    ++out.spans;
  }
}

nurbs_io::CurveData bundled(const std::string& name) {
  return nurbs_io::load_curve(std::string(NURBS_DATA_DIR) + "/curves/" + name + ".json").data;
}

const char* const kBundled[] = {"paper-table1", "butterfly", "circle-r10", "line-3d"};

TEST(ArcScreen, HoldsAboveEverySpansSecondDerivative) {
  for (const char* name : kBundled) {
    SpanCheck check;
    check_spans(Screened(bundled(name)), name, check);
    EXPECT_EQ(check.first_failure, "");
    EXPECT_LE(check.worst_ratio, 1.0) << name;
    std::printf("%-13s %2d spans: |C''| / M2 at most %.6f, M2 / max |C''| at most %.3f\n", name, check.spans,
                check.worst_ratio, check.loosest);
    // A polynomial cubic's C'' is linear in u, its largest value at a span's end: M2 is exact.
    if (std::string(name) == "paper-table1") EXPECT_LT(check.loosest, 1 + 1e-9);  // its rounding budget
  }

  SpanCheck random_check;
  for (std::uint64_t i = 0; i < 10000; ++i) {
    const auto c = i % 2 ? nurbs_stress::make_curl_case(1, i / 2) : nurbs_stress::make_case(1, i / 2);
    check_spans(Screened(c.curve), "case " + std::to_string(i / 2) + (i % 2 ? " (curl)" : ""), random_check);
  }
  EXPECT_EQ(random_check.first_failure, "");
  EXPECT_LE(random_check.worst_ratio, 1.0);
  std::printf("10^4 stress curves: %d spans, %d samples, |C''| / M2 at most %.4f\n", random_check.spans,
              random_check.samples, random_check.worst_ratio);
}

TEST(ArcScreen, LeavesAlmostNoOrdinaryPeriodToThePolygon) {
  // The gate's settings (ci/instruction-gate): 100 mm/s, T = 1 ms, e = 1 um.
  for (const char* name : kBundled) {
    const Screened s(bundled(name));
    for (nurbs::Variant v : nurbs::kAllVariants) {
      auto interp = nurbs::make_interpolator(v, s.curve, nurbs::InterpolationSettings<double>{100.0, 1e-3, 1e-3});
      int periods = 0, tripped = 0;
      while (!interp->finished() && periods < 100000) {
        const nurbs::Period<double> p = interp->step();
        ++periods;
        const auto& U = s.curve.knots();
        const std::size_t from = nurbs::find_span(U, s.curve.degree(), p.u_start);
        const std::size_t to = nurbs::find_span(U, s.curve.degree(), p.u_end);
        const double speed = nurbs::norm(s.poly.derivatives(p.u_start, from)[1]);
        tripped += !s.screen.within(from, to, speed, p.u_end - p.u_start, 2 * p.feed * 1e-3);
        EXPECT_EQ(p.flags & nurbs::kFlagStepBounded, 0u) << name << " " << nurbs::variant_name(v);
      }
      // Crossing a C0 knot (circle-r10's double knots) or a span end on a degree-1 curve is left to
      // the polygon by design; everything else is cleared.
      EXPECT_LT(tripped, std::max(5, periods / 100))
          << name << " " << nurbs::variant_name(v) << ": " << tripped << " of " << periods;
      std::printf("%-13s %-20s %5d periods, %3d left to the polygon\n", name, nurbs::variant_name(v), periods, tripped);
    }
  }
}

}  // namespace
