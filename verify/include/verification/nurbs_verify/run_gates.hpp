#pragma once
// Whether a measured run passes: the gates a user sets on the command line (--max-*) and
// the limits a lookahead run was planned under. The tolerances are nurbs_verify::gates.

#include <optional>
#include <string>
#include <vector>

#include "nurbs_verify/measurement.hpp"

namespace nurbs_verify {

/// The gates of one nurbs-verify call; an empty one is not checked.
struct GateLimits {
  std::optional<double> max_chord_error_mm;    ///< --max-chord-error, mm
  std::optional<double> max_feed_fluctuation;  ///< --max-feed-fluctuation, dimensionless
};

/// What a lookahead run broke of its planned limits, one line each (empty: all hold):
/// tangential acceleration <= kAccelLimitFactor A_max, jerk <= kJerkLimitFactor J_max,
/// chord error <= e_max, feed (arc / T) <= V_max, normal acceleration <=
/// kNormalAccelLimitFactor A_n,max (when given), first and last full period at the start
/// and end feeds (within A_max T), the end exactly at u_end and within kEndPositionTolMm of
/// C(u_end).
std::vector<std::string> motion_failures(const VerifiedRun& run);

/// Adds to `faults` what period k breaks of the rules every period keeps (PeriodRule): a
/// non-finite position, parameter or feed, an arc over gates::kMaxStepArcFactor x its V_k T;
/// only the first period to break each rule is noted. Called for every period as it is measured.
void note_period_faults(std::size_t k, const CommandedPeriod& period, const StepMeasure& measure, double period_s,
                        std::vector<PeriodFault>& faults);

/// What fails every run, whatever the options (one line each, empty: none): its period
/// faults (note_period_faults), a short end, a figure of its JSON that is not finite.
std::vector<std::string> integrity_failures(const VerifiedRun& run);

/// Every failure of a run, one line each: its integrity, the user's gates, then
/// (lookahead) its limits.
std::vector<std::string> run_failures(const VerifiedRun& run, const GateLimits& limits);

/// "paper-table1 chord-limited double at 100 mm/s": a run as failure lines name it.
std::string describe_run(const VerifiedRun& run);

}  // namespace nurbs_verify
