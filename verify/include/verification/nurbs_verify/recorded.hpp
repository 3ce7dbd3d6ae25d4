#pragma once
// A recorded position stream measured against the reference: each sample's foot point on the
// curve and contour error, each step's arc along the curve and chord error against the segment
// the machine moved along. Nothing here comes from core/: the samples carry no parameter.

#include <cstddef>
#include <vector>

#include "nurbs_io/position_stream.hpp"
#include "nurbs_verify/reference_curve.hpp"

namespace nurbs_verify {

struct RecordedMeasures {
  std::vector<double> u_foot;      ///< per sample: the parameter of its closest point
  std::vector<double> contour_mm;  ///< per sample: its distance from the curve, mm
  std::vector<double> arc_mm;      ///< per step k (samples k, k+1): arc between the feet, mm
  std::vector<double> chord_mm;    ///< per step: the curve piece's largest distance from the segment, mm
};

/// Every sample's foot point (FootPointFinder, global), spread over `threads` threads, then
/// each step's arc (arc_length between the feet) and chord error (chord_error_to_segment). A
/// step whose foot moves backwards has the arc of the piece it goes back over, negated.
RecordedMeasures measure_recorded(const ReferenceCurve& curve, const std::vector<nurbs_io::StreamSample>& samples,
                                  unsigned threads);

}  // namespace nurbs_verify
