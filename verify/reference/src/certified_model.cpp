#include "nurbs_verify/certified_model.hpp"

#include <algorithm>

#include "wide_interval.hpp"

namespace nurbs_verify {
namespace {

template <class I>
Vec3Of<I> coefficient(const SeriesVec3Of<I>& s, std::size_t k) {
  return {s[0][k], s[1][k], s[2][k]};
}

template <class I>
Vec3Of<I> scaled(const Vec3Of<I>& v, std::size_t factor) {
  const I f(static_cast<double>(factor));
  return {v.x * f, v.y * f, v.z * f};
}

/// sum_k coefficient[k] t^k over the first n powers.
template <class I>
Vec3Of<I> polynomial(const Vec3Of<I>* coefficient, const I* power, std::size_t n) {
  Vec3Of<I> sum{I(0.0), I(0.0), I(0.0)};
  for (std::size_t k = 0; k < n; ++k) {
    sum.x += coefficient[k].x * power[k];
    sum.y += coefficient[k].y * power[k];
    sum.z += coefficient[k].z * power[k];
  }
  return sum;
}

}  // namespace

template <class I>
TaylorPieceOf<I>::TaylorPieceOf(const CertifiedCurve& curve, std::size_t span, double lo, double hi,
                                const std::array<double, 3>& origin)
    : curve_(&curve), span_(span), lo_(lo), hi_(hi), m_(lo + (hi - lo) / 2), origin_(origin) {
  if (!(lo < hi)) return;
  at_m_ = curve.series<I>(span, m_, m_, origin, kSeriesTerms);
  over_ = curve.series<I>(span, lo, hi, origin, kSeriesTerms);
  // The lowest order whose remainder stays under kModelRemainderMm over the piece: a step much
  // shorter than its span needs 3 or 4, and every box then costs that many terms, not 8.
  const I half = boost::numeric::abs(I(lo) - I(m_));
  for (std::size_t k = kMinModelOrder; k <= kModelOrder && !modelled_; ++k) {
    const I spread = boost::numeric::pow(half, static_cast<int>(k + 1)) * norm(coefficient(over_, k + 1));
    modelled_ = spread.upper() <= kModelRemainderMm;  // false for NaN, inf
    order_ = k;
  }
  const std::size_t K = order_;
  // C = sum c_k t^k + R t^(K+1); C' = sum (k + 1) c_(k+1) t^k + (K + 1) R t^K; C'' likewise.
  for (std::size_t k = 0; k <= K; ++k) c_[k] = coefficient(at_m_, k);
  c_[K + 1] = coefficient(over_, K + 1);
  for (std::size_t k = 0; k <= K; ++k) d1_[k] = scaled(c_[k + 1], k + 1);
  for (std::size_t k = 0; k < K; ++k) d2_[k] = scaled(c_[k + 2], (k + 2) * (k + 1));
}

template <class I>
CertifiedPointOf<I> TaylorPieceOf<I>::evaluate(double lo, double hi, int derivatives, bool with_point) const {
  if (!modelled_) return curve_->evaluate<I>(span_, lo, hi, origin_);
  const std::size_t K = order_;
  const I t = I(lo, hi) - I(m_);
  std::array<I, kModelOrder + 2> power;  // t^k as tight as pow's: even ones from t^2 >= 0, odd ones times t
  power[0] = I(1.0);
  power[1] = t;
  power[2] = boost::numeric::square(t);
  for (std::size_t k = 3; k <= K + 1; ++k) power[k] = power[k - 2] * power[2];
  const I zero(0.0);
  CertifiedPointOf<I> out{{zero, zero, zero}, {zero, zero, zero}, {zero, zero, zero}};
  if (with_point) out.c = polynomial(c_.data(), power.data(), K + 2);
  if (derivatives >= 1) out.d1 = polynomial(d1_.data(), power.data(), K + 1);
  if (derivatives >= 2) out.d2 = polynomial(d2_.data(), power.data(), K);
  return out;
}

template <class I>
BoundOf<I> second_order_upper(const I& g0, const I& g1, const I& g2, const I& S) {
  using B = BoundOf<I>;
  const I c = I(g2.upper()) / I(2.0);
  const auto side = [&](const B& slope, const B& reach) {  // max over 0 <= r <= reach of slope r + c r^2
    const I b(slope), R(reach);
    B best = std::max(B(0), (b * R + c * boost::numeric::square(R)).upper());
    if (c.upper() < 0 && slope > 0) {  // the vertex r = -b / (2 c), when it may lie inside
      const I vertex = -b / (I(2.0) * c);
      if (vertex.lower() <= reach) best = std::max(best, (boost::numeric::square(b) / (I(-4.0) * c)).upper());
    }
    return best;
  };
  return g0.upper() + std::max(side(g1.upper(), S.upper()), side(-g1.lower(), -S.lower()));
}

std::array<double, 3> step_origin(const CertifiedCurve& curve, double a) { return curve.point_near(a); }

template <class I>
std::vector<TaylorPieceOf<I>> taylor_pieces(const CertifiedCurve& curve, double a, double b, PieceOrigin origin) {
  std::vector<double> cuts{a};
  for (double k : curve.breakpoints_inside(a, b)) cuts.push_back(k);
  cuts.push_back(b);
  std::vector<TaylorPieceOf<I>> pieces;
  pieces.reserve(cuts.size() - 1);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    pieces.emplace_back(curve, curve.span_of(cuts[i]), cuts[i], cuts[i + 1],
                        step_origin(curve, origin == PieceOrigin::kStep ? a : cuts[i]));
  return pieces;
}

// The two arithmetics the tier runs in (IntervalPrecision).
template class TaylorPieceOf<Interval>;
template class TaylorPieceOf<WideInterval>;
template double second_order_upper(const Interval&, const Interval&, const Interval&, const Interval&);
template WideReal second_order_upper(const WideInterval&, const WideInterval&, const WideInterval&,
                                     const WideInterval&);
template std::vector<TaylorPieceOf<Interval>> taylor_pieces(const CertifiedCurve&, double, double, PieceOrigin);
template std::vector<TaylorPieceOf<WideInterval>> taylor_pieces(const CertifiedCurve&, double, double, PieceOrigin);

}  // namespace nurbs_verify
