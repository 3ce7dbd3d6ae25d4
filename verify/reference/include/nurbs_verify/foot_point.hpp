#pragma once
// The foot point of a position on the curve: the closest point C(u*), the global minimum of
// |C(u) - q| over the whole domain, in the reference's 50-digit arithmetic. Used to measure a
// recorded stream, whose samples carry no parameter.

#include <array>
#include <cstddef>
#include <vector>

#include "nurbs_verify/reference_curve.hpp"

namespace nurbs_verify {

struct FootPoint {
  Real u;         ///< parameter of the closest point
  Real distance;  ///< |C(u) - q|, mm
};

/// Pieces each breakpoint interval is cut into for the coarse search (a polyline in double).
inline constexpr int kFootSearchPiecesPerSpan = 32;

/// Two closest points whose distances differ by less than this are a tie, mm: the curve passes
/// the position twice (the start and end of a closed curve), and the caller picks by continuity.
inline constexpr double kFootTieMm = 1e-9;

class FootPointFinder {
 public:
  /// Samples the curve once (kFootSearchPiecesPerSpan pieces per breakpoint interval).
  explicit FootPointFinder(const ReferenceCurve& curve);

  /// The closest point to q. Every polyline piece that could hold a point closer than the
  /// best found (its distance minus the piece's deviation from the curve) is refined, nearest
  /// first, by a bracketed Newton on <C(u) - q, C'(u)> = 0; the pieces' ends are candidates too.
  FootPoint closest(const std::array<double, 3>& q) const;

  /// closest() first, then every other point as close within kFootTieMm that lies on a piece
  /// not next to one already listed (one point per place the curve passes q).
  std::vector<FootPoint> closest_ties(const std::array<double, 3>& q) const;

 private:
  struct Piece {
    std::array<double, 3> a, b;    ///< the curve at the piece's ends (double)
    std::array<double, 3> ta, tb;  ///< C' there
    double h;                      ///< its parameter length
    double deviation;              ///< bound on the curve's distance from the chord a-b, mm
    std::size_t first;             ///< index of its start in u_
    bool sign_test;                ///< neither end is a knot where C' may jump
    bool domain_start, domain_end;
  };
  /// Where <C - q, C'> at the piece's ends, in double, puts its closest point to q: an end, inside
  /// (f(start) < 0 < f(end)), or unsure (a value too near 0 to trust, or a knot where C' jumps).
  enum class Minimum { kAtStart, kAtEnd, kInside, kUnsure };
  static Minimum where_minimum(const Piece& p, const std::array<double, 3>& q);
  /// The parameter (0..1 along the piece) of q's foot on the piece's cubic Hermite, from s.
  static double hermite_guess(const Piece& p, const std::array<double, 3>& q, double s);
  /// The closest point of the piece to q, by a bracketed Newton in 50 digits (from the Hermite
  /// guess when the minimum is known to be inside, else from the chord with both ends as candidates).
  FootPoint refine(const std::array<double, 3>& q, const Piece& p, Minimum where) const;

  const ReferenceCurve& curve_;
  std::vector<Real> u_;  ///< sample parameters, increasing
  std::vector<Piece> pieces_;
};

}  // namespace nurbs_verify
