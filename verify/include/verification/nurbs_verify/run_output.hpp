#pragma once
// What nurbs-verify writes: the JSON of a run (the keys data/README.md and the README
// document), the per-period trace CSV, and the table for people.

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nurbs_verify/measurement.hpp"

namespace nurbs_verify {

/// Where and with what the run was made: tool, version, commit, compiler, build type,
/// CPU, host, UTC date.
nlohmann::json run_context();

/// The metrics of one run under the documented keys (units in the names).
nlohmann::json run_to_json(const VerifiedRun& run);

/// "metric NAME is nan" for every number of `doc` that is not finite (written as null, it would
/// pass unseen), NAME its path of keys ("plugin.x"; "list[3]"). A run with one fails.
std::vector<std::string> non_finite_figures(const nlohmann::json& doc);

/// CSV with header k,u_start,u_end,x,y,z,feed_mm_s,arc_mm,chord_mm,segment, one row per
/// period, 17 significant digits. segment: the curve's place (from 1) in its toolpath file,
/// whose segments' rows follow each other in one trace (header only before the first).
void write_trace(std::ostream& out, const VerifiedRun& run, std::size_t segment = 1, bool header = true);

/// CSV u,x,y,z,curvature_per_mm,speed_mm_per_u of the curve itself at `samples` evenly
/// spaced parameters plus every knot, from the reference (for the report's Fig. 2 and 3).
void write_geometry(std::ostream& out, const ReferenceCurve& curve, int samples);

/// A fixed-width table, one row per run.
void print_table(std::ostream& out, const std::vector<VerifiedRun>& runs);

/// lookahead runs only: the motion against its bounds and the time against the
/// time-optimal bound, one line each (nothing when no run is a lookahead run).
void print_motion(std::ostream& out, const std::vector<VerifiedRun>& runs);

/// The same table in Markdown (um for chord errors), with the run context beneath.
void print_markdown(std::ostream& out, const std::vector<VerifiedRun>& runs);

}  // namespace nurbs_verify
