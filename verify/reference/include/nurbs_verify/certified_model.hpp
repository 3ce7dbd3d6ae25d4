#pragma once
// A step's smooth pieces as Taylor models, shared by its arc length and its chord error.
// What it proves: for every u of a piece [lo, hi] (inside one knot span, midpoint m), C(u) - O
// lies in sum_{k <= K} c_k (u - m)^k + R (u - m)^(K+1), c_k the series about m and R its order
// K + 1 coefficient over the whole piece (the Lagrange remainder, certified_series.hpp); C' and
// C'' likewise from the same coefficients. A piece whose remainder would add more than
// kModelRemainderMm is evaluated by the curve itself (de Boor on intervals) instead.

#include <array>
#include <cstddef>
#include <vector>

#include "nurbs_verify/certified_curve.hpp"

namespace nurbs_verify {

/// Orders of a piece's Taylor model of C (the next one is its remainder's): the lowest from
/// kMinModelOrder to kModelOrder whose remainder is small enough.
inline constexpr std::size_t kMinModelOrder = 3, kModelOrder = 7;
/// A model is used where its remainder adds at most this to the curve's enclosure, mm.
inline constexpr double kModelRemainderMm = 1e-15;

template <class I>
class TaylorPieceOf {
 public:
  /// The piece [lo, hi] of span s, about the origin O. The caller holds an IntervalRounding.
  TaylorPieceOf(const CertifiedCurve& curve, std::size_t span, double lo, double hi,
                const std::array<double, 3>& origin);
  std::size_t span() const { return span_; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  const std::array<double, 3>& origin() const { return origin_; }
  /// The curve's degree: 1 makes the piece a straight segment between its ends.
  std::size_t degree() const { return curve_->degree(); }
  /// Whether the piece is a straight segment between its ends (degree 1).
  bool straight() const { return degree() == 1; }
  /// The Bezier points of [lo, hi], a part of the piece, about its origin (CertifiedCurve::bezier_hull).
  std::array<Vec3Of<I>, kCertifiedMaxDegree + 1> hull(double lo, double hi) const {
    return curve_->bezier_hull<I>(span_, lo, hi, origin_);
  }
  std::size_t hull_size() const { return degree() + 1; }
  /// C's series about the midpoint, and about every point of the piece (kSeriesTerms each; a
  /// piece of no length has none).
  const SeriesVec3Of<I>& at_midpoint() const { return at_m_; }
  const SeriesVec3Of<I>& over_piece() const { return over_; }
  /// C's series about u, a point of the piece (kSeriesTerms). The caller holds an IntervalRounding.
  SeriesVec3Of<I> series_at(double u) const { return curve_->series<I>(span_, u, u, origin_, kSeriesTerms); }
  double midpoint() const { return m_; }
  /// K, the model's order: its remainder (order K + 1) adds at most kModelRemainderMm.
  std::size_t order() const { return order_; }
  /// C - O (unless !with_point), and C' and C'' up to `derivatives` (0 to 2; the others left
  /// 0), over [lo, hi], a part of the piece.
  CertifiedPointOf<I> evaluate(double lo, double hi, int derivatives = 2, bool with_point = true) const;
  /// The same at one parameter: by the model where there is one above degree 1 (at most
  /// kModelRemainderMm wider than de Boor's, for a fifth of its work), else by the curve itself
  /// (a line's triangle is one step, and keeps a line's chord error at rounding width:
  /// Measurement.StraightLineIsExact).
  CertifiedPointOf<I> evaluate_at(double u) const {
    return modelled_ && curve_->degree() > 1 ? evaluate(u, u, 2) : curve_->evaluate<I>(span_, u, u, origin_);
  }

 private:
  const CertifiedCurve* curve_;
  std::size_t span_;
  double lo_, hi_, m_;
  std::array<double, 3> origin_;
  SeriesVec3Of<I> at_m_, over_;
  /// The model's coefficients of C, C' and C'' by power of (u - m), remainders last.
  std::array<Vec3Of<I>, kModelOrder + 2> c_, d1_, d2_;
  std::size_t order_ = kModelOrder;  ///< K, the model's order (its remainder's is K + 1)
  bool modelled_ = false;
};
using TaylorPiece = TaylorPieceOf<Interval>;

/// An upper bound of g0 + g1 s + g2 s^2 / 2 over s in S (S about 0; g0, g1, g2 enclosures: a
/// second-order form, g2 the second derivative over the box): g1 s is at most g1.hi s for s >= 0
/// and g1.lo s below, g2 s^2 at most g2.hi s^2; each side's parabola is maximised in closed form,
/// its value enclosed. The form's lower bound is -second_order_upper(-g0, -g1, -g2, S).
template <class I>
BoundOf<I> second_order_upper(const I& g0, const I& g1, const I& g2, const I& S);

/// The origin a step is evaluated about: a double near C(a) (CertifiedCurve::point_near).
std::array<double, 3> step_origin(const CertifiedCurve& curve, double a);

/// About which point a range's pieces are evaluated: the step's (one origin for a chord whose
/// ends every piece shares) or each piece's own span's (a long range's length).
enum class PieceOrigin { kStep, kOwnSpan };

/// The pieces of [a, b] (a <= b), cut at its knots, about step_origin(curve, a) or their own
/// span's. The caller holds an IntervalRounding.
template <class I = Interval>
std::vector<TaylorPieceOf<I>> taylor_pieces(const CertifiedCurve& curve, double a, double b,
                                            PieceOrigin origin = PieceOrigin::kStep);

}  // namespace nurbs_verify
