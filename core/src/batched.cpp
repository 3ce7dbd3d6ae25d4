#include "nurbs/batched.hpp"

#include <algorithm>

namespace nurbs {

BatchedChordLimited::BatchedChordLimited(const std::vector<Channel>& channels) : channels_(channels) {
  const std::size_t width = batched_lane_width();
  const std::size_t n = channels_.size();
  BatchedLanes& L = lanes_;
  L.count = (n + width - 1) / width * width;
  int max_degree = 1;
  for (const auto& c : channels_) max_degree = std::max(max_degree, c.curve->degree());
  L.terms = static_cast<std::size_t>(max_degree) + 1;
  L.stride = 1;
  while (L.stride < L.terms) L.stride *= 2;
  L.stride_shift = 2;
  while ((std::size_t{1} << L.stride_shift) < 4 * L.stride) ++L.stride_shift;
  auto sized = [&](auto& v) { v.assign(L.count, {}); };
  for (auto* v : {&L.u,           &L.c0x,          &L.c0y,
                  &L.c0z,         &L.c1x,          &L.c1y,
                  &L.c1z,         &L.c2x,          &L.c2y,
                  &L.c2z,         &L.g_speed2,     &L.g_speed,
                  &L.g_inv_speed, &L.g_inv_speed2, &L.g_second_order,
                  &L.g_bend,      &L.feed,         &L.period,
                  &L.rho_c,       &L.min_feed,     &L.u_end,
                  &L.end_snap,    &L.out_u_start,  &L.out_feed,
                  &L.span_origin, &L.span_end,     &L.span_stationary,
                  &L.span_screen})
    sized(*v);
  for (auto* v : {&L.span, &L.active, &L.knot_offset, &L.coeff_offset, &L.slot_base, &L.rational, &L.out_status,
                  &L.out_flags, &L.needs_scalar})
    sized(*v);
  for (std::size_t i = 0; i < L.count; ++i) {
    // Padding lanes repeat channel 0 and stay inactive.
    const Channel& ch = channels_[i < n ? i : 0];
    const NurbsCurve<double>& curve = *ch.curve;
    if (i < n)
      scalar_.push_back(std::make_unique<BasicInterpolator<double, ChordLimitedRule<double>>>(curve, ch.settings));
    const auto& scalar = *scalar_[i < n ? i : 0];
    L.feed[i] = ch.settings.feed;
    L.period[i] = ch.settings.period;
    L.rho_c[i] = scalar.rule().rho_c;
    L.min_feed[i] = scalar.rule().min_feed;
    L.u_end[i] = curve.u_end();
    L.end_snap[i] = scalar.end_snap();
    L.rational[i] = scalar.polynomials().rational() ? 1 : 0;
    L.knot_offset[i] = static_cast<std::int64_t>(L.knots.size());
    for (std::size_t k = 0; k < curve.knots().size(); ++k) {
      L.knots.push_back(curve.knots()[k]);
      L.stationary.push_back(
          k <= curve.n() && k >= static_cast<std::size_t>(curve.degree()) && scalar.stationary_span(k) ? 1.0 : 0.0);
    }
    L.coeff_offset[i] = static_cast<std::int64_t>(L.coeffs.size());
    const auto p = static_cast<std::size_t>(curve.degree());
    for (std::size_t s = p; s <= curve.n(); ++s) {
      for (std::size_t k = 0; k < L.stride; ++k) {
        const bool present = k <= p && k < L.terms && curve.knots()[s] < curve.knots()[s + 1];
        for (int c = 0; c < 4; ++c)
          L.coeffs.push_back(present ? scalar.polynomials().coefficient(s, static_cast<int>(k))[c] : 0.0);
      }
    }
  }
  // Origins: one per span, at coeff_offset / (4 * stride) in span units.
  L.origins.assign(L.coeffs.size() / (4 * L.stride), 0.0);
  L.screens.assign(L.origins.size(), 0.0);
  for (std::size_t i = 0; i < L.count; ++i) {
    const NurbsCurve<double>& curve = *channels_[i < n ? i : 0].curve;
    const auto& scalar = *scalar_[i < n ? i : 0];
    const auto base = static_cast<std::size_t>(L.coeff_offset[i]) / (4 * L.stride);
    L.slot_base[i] = static_cast<std::int64_t>(base) - curve.degree();
    for (std::size_t s = static_cast<std::size_t>(curve.degree()); s <= curve.n(); ++s)
      if (curve.knots()[s] < curve.knots()[s + 1]) {
        L.origins[base + s - static_cast<std::size_t>(curve.degree())] = scalar.polynomials().origin(s);
        L.screens[base + s - static_cast<std::size_t>(curve.degree())] = scalar.screen().half_bound(s);
      }
  }
  L.span_coef.assign(L.terms * 4 * L.count, 0.0);
  reset();
}

void BatchedChordLimited::refresh_span(std::size_t i) noexcept {
  BatchedLanes& L = lanes_;
  const auto span = L.span[i];
  const auto slot = static_cast<std::size_t>(L.slot_base[i] + span);
  for (std::size_t k = 0; k < L.terms; ++k)
    for (std::size_t c = 0; c < 4; ++c)
      L.span_coef[(k * 4 + c) * L.count + i] = L.coeffs[(slot * L.stride + k) * 4 + c];
  L.span_origin[i] = L.origins[slot];
  L.span_screen[i] = L.screens[slot];
  L.span_end[i] = L.knots[static_cast<std::size_t>(L.knot_offset[i] + span + 1)];
  L.span_stationary[i] = L.stationary[static_cast<std::size_t>(L.knot_offset[i] + span)];
}

void BatchedChordLimited::reset() noexcept {
  for (std::size_t i = 0; i < lanes_.count; ++i) {
    const std::size_t src = i < channels_.size() ? i : 0;
    scalar_[src]->reset();
    store_lane(i, scalar_[src]->state());
    lanes_.active[i] = i < channels_.size() ? 1 : 0;
    lanes_.out_status[i] = static_cast<std::int64_t>(i < channels_.size() ? StepStatus::kFull : StepStatus::kFinished);
    lanes_.out_flags[i] = 0;
    lanes_.out_feed[i] = 0;
    lanes_.out_u_start[i] = lanes_.u[i];
    refresh_span(i);
  }
}

void BatchedChordLimited::store_lane(std::size_t i,
                                     const BasicInterpolator<double, ChordLimitedRule<double>>::State& s) {
  BatchedLanes& L = lanes_;
  L.u[i] = s.u;
  L.span[i] = static_cast<std::int64_t>(s.span);
  L.c0x[i] = s.d[0].x, L.c0y[i] = s.d[0].y, L.c0z[i] = s.d[0].z;
  L.c1x[i] = s.d[1].x, L.c1y[i] = s.d[1].y, L.c1z[i] = s.d[1].z;
  L.c2x[i] = s.d[2].x, L.c2y[i] = s.d[2].y, L.c2z[i] = s.d[2].z;
  L.g_speed2[i] = s.g.speed2, L.g_speed[i] = s.g.speed, L.g_inv_speed[i] = s.g.inv_speed;
  L.g_inv_speed2[i] = s.g.inv_speed2, L.g_second_order[i] = s.g.second_order, L.g_bend[i] = s.g.bend;
  L.active[i] = s.finished ? 0 : 1;
}

void BatchedChordLimited::step() noexcept {
  BatchedLanes& L = lanes_;
  batched_step_kernel(L);
  scalar_periods_ = 0;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (!L.needs_scalar[i]) continue;
    auto& s = *scalar_[i];
    s.set_state({L.u[i],
                 static_cast<std::size_t>(L.span[i]),
                 {Vec3<double>(L.c0x[i], L.c0y[i], L.c0z[i]), Vec3<double>(L.c1x[i], L.c1y[i], L.c1z[i]),
                  Vec3<double>(L.c2x[i], L.c2y[i], L.c2z[i])},
                 {L.g_speed2[i], L.g_speed[i], L.g_inv_speed[i], L.g_inv_speed2[i], L.g_second_order[i], L.g_bend[i]},
                 false});
    const Period<double> p = s.step();
    store_lane(i, s.state());
    refresh_span(i);
    L.out_u_start[i] = p.u_start;
    L.out_feed[i] = p.feed;
    L.out_status[i] = static_cast<std::int64_t>(p.status);
    L.out_flags[i] = p.flags;
    ++scalar_periods_;
  }
}

bool BatchedChordLimited::finished() const noexcept {
  for (std::size_t i = 0; i < channels_.size(); ++i)
    if (lanes_.active[i]) return false;
  return true;
}

Period<double> BatchedChordLimited::period(std::size_t i) const noexcept {
  const BatchedLanes& L = lanes_;
  Period<double> p;
  p.u_start = L.out_u_start[i];
  p.u_end = L.u[i];
  p.position = Vec3<double>(L.c0x[i], L.c0y[i], L.c0z[i]);
  p.feed = L.out_feed[i];
  p.status = static_cast<StepStatus>(L.out_status[i]);
  p.flags = static_cast<std::uint32_t>(L.out_flags[i]);
  return p;
}

}  // namespace nurbs
