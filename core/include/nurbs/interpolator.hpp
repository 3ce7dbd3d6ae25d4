#pragma once
// The one interface every interpolator variant satisfies: set up once (may allocate,
// may throw), then step() once per period (never allocates, never throws).

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "nurbs/limits.hpp"
#include "nurbs/period.hpp"

namespace nurbs {

/// The run parameters, in the units the controller uses.
template <class Scalar>
struct InterpolationSettings {
  Scalar feed{0};             ///< commanded feed V_c, mm/s, > 0
  Scalar period{0};           ///< interpolation period T, s, > 0
  Scalar chord_tolerance{0};  ///< e_max, mm; > 0 for chord-limited, ignored (0) otherwise
  // The look-ahead variant's motion bounds (the others ignore them).
  Scalar max_accel{0};     ///< A_max, tangential, mm/s^2, > 0 for lookahead
  Scalar max_jerk{0};      ///< J_max, tangential, mm/s^3, > 0 for lookahead
  Scalar normal_accel{0};  ///< A_n,max, mm/s^2 (0: no normal-acceleration limit)
  Scalar start_feed{0};    ///< feed at the start of the curve, mm/s, in [0, V_c]
  Scalar end_feed{0};      ///< feed at the end of the curve, mm/s, in [0, V_c]
};

/// Throws std::invalid_argument naming the setting when a value is not finite and > 0.
template <class Scalar>
void validate_settings(const InterpolationSettings<Scalar>& s, bool needs_chord_tolerance) {
  using std::isfinite;
  auto check = [](const Scalar& v, const char* name, const char* unit) {
    if (!isfinite(v) || !(v > Scalar(0)))
      throw std::invalid_argument(std::string(name) + " must be a finite number > 0 " + unit + " (got " +
                                  std::to_string(static_cast<double>(v)) + ")");
  };
  check(s.feed, "feed", "mm/s");
  check(s.period, "period", "s");
  if (needs_chord_tolerance) check(s.chord_tolerance, "chord tolerance", "mm");
  if (s.chord_tolerance > Scalar(0) && s.chord_tolerance < Scalar(kMinChordToleranceMm))
    throw std::invalid_argument(
        "chord tolerance " + (std::ostringstream() << s.chord_tolerance).str() +
        " mm is below kMinChordToleranceMm = " + (std::ostringstream() << kMinChordToleranceMm).str() +
        " mm (1 nm: no machine resolves less)");
}

template <class Scalar>
class Interpolator {
 public:
  virtual ~Interpolator() = default;
  /// Advance one period. Never throws, never allocates. After the period that reports
  /// StepStatus::kLast, further calls report kFinished and do not move.
  virtual Period<Scalar> step() noexcept = 0;
  /// Back to u_begin, ready for a new run with the same settings.
  virtual void reset() noexcept = 0;
  /// Current parameter u_k.
  virtual Scalar u() const noexcept = 0;
  /// True once the period landing on u_end has been reported.
  virtual bool finished() const noexcept = 0;
  /// The variant's name as used on command lines ("taylor2", ...).
  virtual const char* name() const noexcept = 0;
};

}  // namespace nurbs
