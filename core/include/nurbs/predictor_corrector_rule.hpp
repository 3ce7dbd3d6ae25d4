#pragma once
// predictor-corrector: chord-limited's feed and eq. 10's step as the prediction, then Newton
// on the step's arc length so that it covers exactly V_k T.

#include "nurbs/chord_limited_rule.hpp"

namespace nurbs {

template <class Scalar>
struct PredictorCorrectorRule : ChordLimitedRule<Scalar> {
  static constexpr const char* kName = "predictor-corrector";
  using ChordLimitedRule<Scalar>::ChordLimitedRule;
  /// Corrects eq. 10's step to the arc V_k T (two safeguarded Newton steps, 5-point
  /// Gauss-Legendre per knot span).
  template <class Planner>
  void refine(const Planner& planner, const LocalGeometry<Scalar>&, Scalar& feed, Scalar& du) const noexcept {
    du = planner.arc_corrected(du, feed);
  }
};

}  // namespace nurbs
