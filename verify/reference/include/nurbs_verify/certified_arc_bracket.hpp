#pragma once
// A short range's arc length enclosed fast, for a check run inside every period (nurbs-stress):
// between the sum of its pieces' chords and the sum of their control polygons. The pieces are
// the range's parts on each knot span, halved widest-first; their Bezier points are the certified
// tier's (CertifiedCurve::bezier_hull, outward rounded). What it proves: a rational Bezier piece
// with positive weights is no longer than its control polygon (de Casteljau, rational or not,
// cuts corners: P&T section 1.4) and no shorter than its chord, so the arc lies in the returned
// [lo, hi]. It allocates nothing once built.

#include <cstddef>
#include <vector>

#include "nurbs_verify/certified_curve.hpp"
#include "nurbs_verify/certified_step.hpp"

namespace nurbs_verify {

class CertifiedArcBracket {
 public:
  /// `max_pieces`: the most pieces one call halves into (more if the range meets more spans).
  CertifiedArcBracket(const CertifiedCurve& curve, std::size_t max_pieces);

  /// The arc over [a, b] (a <= b in the domain), halved until its upper end is at most `limit`
  /// or its lower end over it, and then, where the upper end is over `refine_above`, until its
  /// width is within `resolution` (relative) of it; or until max_pieces.
  Enclosure against(double a, double b, double limit, double refine_above, double resolution) const;

 private:
  struct Piece {
    std::size_t span = 0;
    double lo = 0, hi = 0;
    double chord = 0, polygon = 0;  ///< the piece's arc lies in [chord, polygon], mm
    double gap() const { return polygon - chord; }
  };
  Piece piece(std::size_t span, double lo, double hi, const std::array<double, 3>& origin) const;

  const CertifiedCurve& curve_;
  std::size_t max_pieces_;
  mutable std::vector<Piece> pieces_;  // reserved: a call allocates nothing
};

}  // namespace nurbs_verify
