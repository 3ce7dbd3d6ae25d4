#pragma once
// The peer libraries a user would otherwise call, each behind one small interface so the
// same chord-limited period (core's own formulas, eq. 10 and 15-17) runs on every
// evaluator. Each peer lives in its own translation unit, built only when CMake found it.
// The call through this interface is virtual; ours is timed through the concrete type.
// The difference (about 1 ns) is noted in bench/README.md.

#include <memory>
#include <string>
#include <vector>

#include "nurbs/evaluate.hpp"
#include "nurbs_io/curve_file.hpp"

namespace bench {

class PeerCurve {
 public:
  virtual ~PeerCurve() = default;
  /// C, C', C'' at u (mm, mm/u, mm/u^2).
  virtual nurbs::Derivatives<2, double> derivatives(double u) = 0;
};

struct PeerFactory {
  std::string name;  ///< e.g. "sisl", "occt-bspline", "occt-adaptor", "eigen"
  std::unique_ptr<PeerCurve> (*make)(const nurbs_io::CurveData&);
};

/// Every peer compiled into this binary.
std::vector<PeerFactory> available_peers();

/// Peers CMake looked for but did not find (printed in the context).
std::vector<std::string> missing_peers();

}  // namespace bench
