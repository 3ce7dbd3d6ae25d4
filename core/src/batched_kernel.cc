// The SIMD period of the batched interpolator, compiled once per Highway target (SSE4,
// AVX2, AVX-512 on x86-64; NEON on aarch64) and dispatched at run time. Every formula is
// written in the scalar code's operation order (basic_interpolator.hpp,
// parameter_update.hpp, span_polynomials.hpp) with no fused multiply-add, so a lane
// reproduces the scalar chord-limited variant; lanes that need anything but the common
// path are flagged for the scalar code (needs_scalar) and left untouched here.

// No SVE targets (HWY_DISABLED_TARGETS, core/CMakeLists.txt): the kernel keeps vectors in
// arrays, which SVE's sizeless types cannot be.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "batched_kernel.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cstdint>
#include <limits>

#include "nurbs/basic_interpolator.hpp"
#include "nurbs/batched.hpp"
#include "nurbs/estrin.hpp"

HWY_BEFORE_NAMESPACE();
namespace nurbs {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

std::size_t LaneWidth() { return hn::Lanes(hn::ScalableTag<double>()); }

// estrin.hpp's tree on vectors, terms [First, First + N) of c, powers[j] = x^(2^j).
template <int First, int N, class V>
HWY_INLINE V EstrinTree(const V* c, const V* powers) {
  if constexpr (N == 1) {
    return c[First];
  } else {
    constexpr int m = detail::estrin_split(N);
    return hn::Add(EstrinTree<First, m>(c, powers),
                   hn::Mul(EstrinTree<First + m, N - m>(c, powers), powers[detail::log2_of(m)]));
  }
}

// n terms (n = MaxTerms, MaxTerms - 1 or MaxTerms - 2: the polynomial and its derivatives)
// with the tree unrolled for each.
template <std::int64_t MaxTerms, class V>
HWY_INLINE V EstrinFixed(const V* c, std::int64_t n, V x) {
  const V x2 = hn::Mul(x, x), x4 = hn::Mul(x2, x2), x8 = hn::Mul(x4, x4);
  const V powers[4] = {x, x2, x4, x8};
  if (n == MaxTerms) return EstrinTree<0, static_cast<int>(MaxTerms)>(c, powers);
  if constexpr (MaxTerms > 1) {
    if (n == MaxTerms - 1) return EstrinTree<0, static_cast<int>(MaxTerms - 1)>(c, powers);
  }
  if constexpr (MaxTerms > 2) {
    if (n == MaxTerms - 2) return EstrinTree<0, static_cast<int>(MaxTerms - 2)>(c, powers);
  }
  return hn::Zero(hn::DFromV<V>());
}

// Terms > 0: the polynomial length fixed at compile time (the loops below unroll and the
// coefficient arrays stay in registers); 0: read from L (degrees above 5).
template <std::int64_t Terms>
void StepKernelFor(BatchedLanes& L) {
  const hn::ScalableTag<double> d;
  const hn::RebindToSigned<decltype(d)> di;
  using V = hn::Vec<decltype(d)>;
  using VI = hn::Vec<decltype(di)>;
  const std::size_t N = hn::Lanes(d);
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0), two = hn::Set(d, 2.0), four = hn::Set(d, 4.0);
  const V half = hn::Set(d, 0.5);
  const V inf = hn::Set(d, std::numeric_limits<double>::infinity());
  const V tail = hn::Set(d, kTailMerge);
  const VI ione = hn::Set(di, 1), izero = hn::Zero(di);  // ione: needs_scalar flag
  const VI kFull = hn::Set(di, static_cast<std::int64_t>(StepStatus::kFull));
  const VI kFinished = hn::Set(di, static_cast<std::int64_t>(StepStatus::kFinished));
  const std::int64_t terms = Terms > 0 ? Terms : static_cast<std::int64_t>(L.terms);

  for (std::size_t i = 0; i < L.count; i += N) {
    const auto active = hn::RebindMask(d, hn::Ne(hn::LoadU(di, &L.active[i]), izero));
    const V u = hn::LoadU(d, &L.u[i]);
    const V c2x = hn::LoadU(d, &L.c2x[i]), c2y = hn::LoadU(d, &L.c2y[i]), c2z = hn::LoadU(d, &L.c2z[i]);
    const V feed_c = hn::LoadU(d, &L.feed[i]), T = hn::LoadU(d, &L.period[i]), rho_c = hn::LoadU(d, &L.rho_c[i]);

    // A stationary span at u_k is the scalar code's business (it skips it).
    auto slow = hn::Or(hn::Gt(hn::LoadU(d, &L.span_stationary[i]), zero), hn::Not(active));

    // The local geometry at u_k, made by the previous period (local_geometry.hpp).
    const V speed2 = hn::LoadU(d, &L.g_speed2[i]), speed = hn::LoadU(d, &L.g_speed[i]);
    const V inv = hn::LoadU(d, &L.g_inv_speed[i]);
    const V second = hn::LoadU(d, &L.g_second_order[i]), bend = hn::LoadU(d, &L.g_bend[i]);

    // chord_limited_feed (eq. 15-17), parameter_update.hpp.
    const V speed3 = hn::Mul(speed2, speed), limit = hn::Mul(rho_c, bend);
    const V feed = hn::IfThenElse(hn::Lt(speed3, limit), hn::Mul(feed_c, hn::Sqrt(hn::Div(speed3, limit))), feed_c);
    slow = hn::Or(slow, hn::Not(hn::Ge(feed, hn::LoadU(d, &L.min_feed[i]))));  // the floor: scalar

    // taylor2_increment (eq. 10) and the degenerate-speed test of safeguarded_increment.
    const V s = hn::Mul(feed, T);
    const V first_order = hn::Mul(s, inv);
    const V du = hn::Sub(first_order, hn::Mul(hn::Mul(s, s), second));
    // Eq. 10's series limit (second-order term over half the first): the scalar code's.
    slow = hn::Or(slow, hn::Lt(du, hn::Mul(half, first_order)));
    const auto usable = hn::And(hn::Lt(hn::Abs(du), inf), hn::Gt(du, zero));
    const V accel2 = hn::Add(hn::Add(hn::Mul(c2x, c2x), hn::Mul(c2y, c2y)), hn::Mul(c2z, c2z));
    const V du2 = hn::Mul(du, du);
    const auto capped = hn::Gt(hn::Mul(hn::Mul(du2, du2), accel2), hn::Mul(hn::Mul(four, s), s));
    slow = hn::Or(slow, hn::Or(hn::Not(usable), capped));

    // The end of the curve is the scalar code's business too, and so is a step below the
    // resolution of u (u + du == u: the scalar code moves one ulp).
    const V u_next = hn::Add(u, du);
    slow = hn::Or(slow, hn::Not(hn::Gt(u_next, u)));
    const V snap = hn::Max(hn::LoadU(d, &L.end_snap[i]), hn::Mul(du, tail));
    slow = hn::Or(slow, hn::Not(hn::Lt(u_next, hn::Sub(hn::LoadU(d, &L.u_end[i]), snap))));

    // A period that crosses into the next span is the scalar code's too (find_span, and the
    // new span's coefficients loaded into this lane's cache afterwards).
    slow = hn::Or(slow, hn::Not(hn::Lt(u_next, hn::LoadU(d, &L.span_end[i]))));

    // SpanPolynomials::evaluate: Estrin's scheme (estrin.hpp) on the lane's cached span
    // coefficients and on those of the derivatives, (k + 1) a_{k+1} and (k + 1)(k + 2) a_{k+2}.
    const V t = hn::Sub(u_next, hn::LoadU(d, &L.span_origin[i]));
    auto coeff = [&](std::int64_t k, int c) {
      return hn::LoadU(d, &L.span_coef[static_cast<std::size_t>(k * 4 + c) * L.count + i]);
    };
    auto estrin = [&](V* c, std::int64_t n, V x) {
      if constexpr (Terms > 0) {
        return EstrinFixed<Terms>(c, n, x);
      } else {
        if (n <= 0) return zero;
        while (n > 1) {
          const std::int64_t half = n / 2;
          for (std::int64_t j = 0; j < half; ++j) c[j] = hn::Add(c[2 * j], hn::Mul(c[2 * j + 1], x));
          if (n & 1) c[half] = c[n - 1];
          n = half + (n & 1);
          x = hn::Mul(x, x);
        }
        return c[0];
      }
    };
    V v[4], d1[4], d2[4];
    for (int c = 0; c < 4; ++c) {
      V c0[kMaxDegree + 1], c1[kMaxDegree + 1], c2[kMaxDegree + 1];
      for (std::int64_t k = 0; k < terms; ++k) c0[k] = coeff(k, c);
      for (std::int64_t k = 0; k + 1 < terms; ++k)
        c1[k] = hn::Mul(coeff(k + 1, c), hn::Set(d, static_cast<double>(k + 1)));
      for (std::int64_t k = 0; k + 2 < terms; ++k)
        c2[k] = hn::Mul(coeff(k + 2, c), hn::Set(d, static_cast<double>((k + 1) * (k + 2))));
      v[c] = estrin(c0, terms, t);
      d1[c] = estrin(c1, terms - 1, t);
      d2[c] = estrin(c2, terms - 2, t);
    }
    // Quotient rule as in SpanPolynomials. A lane of a non-rational curve runs it with
    // w = 1, w' = w'' = 0 exactly (its w polynomial is 1 only up to rounding): then N1 = A',
    // N2 = A'', r = 1, and every product below reproduces the scalar code's plain values and
    // local_geometry() bit for bit, so one formula serves both kinds of lane.
    const auto rational = hn::RebindMask(d, hn::Ne(hn::LoadU(di, &L.rational[i]), izero));
    const V w = hn::IfThenElse(rational, v[3], one);
    const V w1 = hn::IfThenElseZero(rational, d1[3]), w2 = hn::IfThenElseZero(rational, d2[3]);
    const V r = hn::Div(one, w);
    const V r2 = hn::Mul(r, r);
    const V r3 = hn::Mul(r2, r);
    const V ww = hn::Mul(w, w), ww2 = hn::Mul(w, w2), w1x2 = hn::Mul(two, w1);
    V C0[3], C1[3], C2[3], n1[3], n2[3];
    for (int c = 0; c < 3; ++c) n1[c] = hn::Sub(hn::Mul(w, d1[c]), hn::Mul(w1, v[c]));
    for (int c = 0; c < 3; ++c) n2[c] = hn::Sub(hn::Sub(hn::Mul(ww, d2[c]), hn::Mul(w1x2, n1[c])), hn::Mul(ww2, v[c]));
    for (int c = 0; c < 3; ++c) {
      C0[c] = hn::Mul(v[c], r);
      C1[c] = hn::Mul(n1[c], r2);
      C2[c] = hn::Mul(n2[c], r3);
    }

    // The next local geometry: local_geometry_homogeneous (local_geometry.hpp), same
    // operation order.
    auto dot3 = [](const V* a, const V* b) {
      return hn::Add(hn::Add(hn::Mul(a[0], b[0]), hn::Mul(a[1], b[1])), hn::Mul(a[2], b[2]));
    };
    auto cross3 = [](const V* a, const V* b, V* out) {
      out[0] = hn::Sub(hn::Mul(a[1], b[2]), hn::Mul(a[2], b[1]));
      out[1] = hn::Sub(hn::Mul(a[2], b[0]), hn::Mul(a[0], b[2]));
      out[2] = hn::Sub(hn::Mul(a[0], b[1]), hn::Mul(a[1], b[0]));
    };
    V G[6];  // speed2, speed, inv_speed, inv_speed2, second_order, bend
    {
      const V q = dot3(n1, n1);
      const V root = hn::Sqrt(q);
      const V inv_q = hn::IfThenElseZero(hn::Gt(q, zero), hn::Div(one, q));
      const V r4 = hn::Mul(r2, r2);
      const V r5 = hn::Mul(r4, r);
      V b[3];
      cross3(n1, n2, b);
      for (auto& bc : b) bc = hn::Mul(bc, r5);
      G[0] = hn::Mul(q, r4);
      G[1] = hn::Mul(root, r2);
      G[2] = hn::Mul(root, hn::Mul(ww, inv_q));
      G[3] = hn::Mul(hn::Mul(ww, ww), inv_q);
      G[4] = hn::Mul(hn::Mul(hn::Mul(hn::Mul(dot3(n1, n2), r5), G[3]), G[3]), half);
      G[5] = hn::Sqrt(dot3(b, b));
    }

    // The arc screen over [u_k, u_next] (ArcScreen::within, the same operation order; a lane
    // crossing a knot is already the scalar code's): a lane it does not clear is the scalar
    // code's to bound (BasicInterpolator::bounded_step).
    {
      const V h = hn::Sub(u_next, u);
      const V arc = hn::Mul(h, hn::Add(speed, hn::Mul(h, hn::LoadU(d, &L.span_screen[i]))));
      const V longest = hn::Mul(feed, hn::Mul(hn::Set(d, kMaxPeriodArcFactor), T));
      slow = hn::Or(slow, hn::Not(hn::Le(arc, longest)));
    }
    const auto fast = hn::Not(slow);

    // Fast lanes take the new state; the others keep theirs for the scalar code.
    double* const c0p[3] = {&L.c0x[i], &L.c0y[i], &L.c0z[i]};
    double* const c1p[3] = {&L.c1x[i], &L.c1y[i], &L.c1z[i]};
    double* const c2p[3] = {&L.c2x[i], &L.c2y[i], &L.c2z[i]};
    double* const gp[6] = {&L.g_speed2[i],     &L.g_speed[i],        &L.g_inv_speed[i],
                           &L.g_inv_speed2[i], &L.g_second_order[i], &L.g_bend[i]};
    for (int k = 0; k < 6; ++k) hn::StoreU(hn::IfThenElse(fast, G[k], hn::LoadU(d, gp[k])), d, gp[k]);
    for (int c = 0; c < 3; ++c) {
      hn::StoreU(hn::IfThenElse(fast, C0[c], hn::LoadU(d, c0p[c])), d, c0p[c]);
      hn::StoreU(hn::IfThenElse(fast, C1[c], hn::LoadU(d, c1p[c])), d, c1p[c]);
      hn::StoreU(hn::IfThenElse(fast, C2[c], hn::LoadU(d, c2p[c])), d, c2p[c]);
    }
    const auto fast_i = hn::RebindMask(di, fast);
    const auto active_i = hn::RebindMask(di, active);
    hn::StoreU(hn::IfThenElse(fast, u_next, u), d, &L.u[i]);
    hn::StoreU(u, d, &L.out_u_start[i]);
    hn::StoreU(hn::IfThenElseZero(active, feed), d, &L.out_feed[i]);
    hn::StoreU(hn::IfThenElse(active_i, kFull, kFinished), di, &L.out_status[i]);
    hn::StoreU(izero, di, &L.out_flags[i]);
    hn::StoreU(hn::IfThenElseZero(hn::AndNot(fast_i, active_i), ione), di, &L.needs_scalar[i]);
  }
}

void StepKernel(BatchedLanes& L) {
  switch (L.terms) {
    case 2: return StepKernelFor<2>(L);
    case 3: return StepKernelFor<3>(L);
    case 4: return StepKernelFor<4>(L);
    case 5: return StepKernelFor<5>(L);
    case 6: return StepKernelFor<6>(L);
    default: return StepKernelFor<0>(L);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace nurbs
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace nurbs {
HWY_EXPORT(LaneWidth);
HWY_EXPORT(StepKernel);

std::size_t batched_lane_width() { return HWY_DYNAMIC_DISPATCH(LaneWidth)(); }

const char* batched_target_name() {
  // The best target this CPU supports among those compiled: what dispatch picks.
  return hwy::TargetName(static_cast<std::int64_t>(hwy::SupportedAndGeneratedTargets()[0]));
}

void batched_step_kernel(BatchedLanes& lanes) noexcept { HWY_DYNAMIC_DISPATCH(StepKernel)(lanes); }
}  // namespace nurbs
#endif
