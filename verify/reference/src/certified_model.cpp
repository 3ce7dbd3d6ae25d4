#include "nurbs_verify/certified_model.hpp"

#include <algorithm>

namespace nurbs_verify {
namespace {

IntervalVec3 coefficient(const SeriesVec3& s, std::size_t k) { return {s[0][k], s[1][k], s[2][k]}; }

IntervalVec3 scaled(const IntervalVec3& v, std::size_t factor) {
  const Interval f(static_cast<double>(factor));
  return {v.x * f, v.y * f, v.z * f};
}

/// sum_k coefficient[k] t^k over the first n powers.
IntervalVec3 polynomial(const IntervalVec3* coefficient, const Interval* power, std::size_t n) {
  IntervalVec3 sum{Interval(0.0), Interval(0.0), Interval(0.0)};
  for (std::size_t k = 0; k < n; ++k) {
    sum.x += coefficient[k].x * power[k];
    sum.y += coefficient[k].y * power[k];
    sum.z += coefficient[k].z * power[k];
  }
  return sum;
}

}  // namespace

TaylorPiece::TaylorPiece(const CertifiedCurve& curve, std::size_t span, double lo, double hi,
                         const std::array<double, 3>& origin)
    : curve_(&curve), span_(span), lo_(lo), hi_(hi), m_(lo + (hi - lo) / 2), origin_(origin) {
  if (!(lo < hi)) return;
  at_m_ = curve.series(span, m_, m_, origin, kSeriesTerms);
  over_ = curve.series(span, lo, hi, origin, kSeriesTerms);
  // The lowest order whose remainder stays under kModelRemainderMm over the piece: a step much
  // shorter than its span needs 3 or 4, and every box then costs that many terms, not 8.
  const Interval half = boost::numeric::abs(Interval(lo) - Interval(m_));
  for (std::size_t k = kMinModelOrder; k <= kModelOrder && !modelled_; ++k) {
    const Interval spread = boost::numeric::pow(half, static_cast<int>(k + 1)) * norm(coefficient(over_, k + 1));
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

CertifiedPoint TaylorPiece::evaluate(double lo, double hi, int derivatives, bool with_point) const {
  if (!modelled_) return curve_->evaluate(span_, lo, hi, origin_);
  const std::size_t K = order_;
  const Interval t = Interval(lo, hi) - Interval(m_);
  std::array<Interval, kModelOrder + 2> power;  // t^k as tight as pow's: even ones from t^2 >= 0, odd ones times t
  power[0] = Interval(1.0);
  power[1] = t;
  power[2] = boost::numeric::square(t);
  for (std::size_t k = 3; k <= K + 1; ++k) power[k] = power[k - 2] * power[2];
  const Interval zero(0.0);
  CertifiedPoint out{{zero, zero, zero}, {zero, zero, zero}, {zero, zero, zero}};
  if (with_point) out.c = polynomial(c_.data(), power.data(), K + 2);
  if (derivatives >= 1) out.d1 = polynomial(d1_.data(), power.data(), K + 1);
  if (derivatives >= 2) out.d2 = polynomial(d2_.data(), power.data(), K);
  return out;
}

double second_order_upper(const Interval& g0, const Interval& g1, const Interval& g2, const Interval& S) {
  const Interval c = Interval(g2.upper()) / Interval(2.0);
  const auto side = [&](double slope, double reach) {  // max over 0 <= r <= reach of slope r + c r^2
    const Interval b(slope), R(reach);
    double best = std::max(0.0, (b * R + c * boost::numeric::square(R)).upper());
    if (c.upper() < 0 && slope > 0) {  // the vertex r = -b / (2 c), when it may lie inside
      const Interval vertex = -b / (Interval(2.0) * c);
      if (vertex.lower() <= reach) best = std::max(best, (boost::numeric::square(b) / (Interval(-4.0) * c)).upper());
    }
    return best;
  };
  return g0.upper() + std::max(side(g1.upper(), S.upper()), side(-g1.lower(), -S.lower()));
}

const std::array<double, 3>& step_origin(const CertifiedCurve& curve, double a) {
  return curve.control_point(curve.span_of(a) - curve.degree());
}

std::vector<TaylorPiece> taylor_pieces(const CertifiedCurve& curve, double a, double b, PieceOrigin origin) {
  std::vector<double> cuts{a};
  for (double k : curve.breakpoints_inside(a, b)) cuts.push_back(k);
  cuts.push_back(b);
  std::vector<TaylorPiece> pieces;
  pieces.reserve(cuts.size() - 1);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    pieces.emplace_back(curve, curve.span_of(cuts[i]), cuts[i], cuts[i + 1],
                        step_origin(curve, origin == PieceOrigin::kStep ? a : cuts[i]));
  return pieces;
}

}  // namespace nurbs_verify
