#pragma once
// The one place that names nurbs-verify's per-run and per-curve output files: the same
// function names a file when it is written and when the JSON records it.
//   --trace BASE      one trace, or a recorded stream (one per-sample trace): BASE. Several
//                     (one a run unit: a file's runs of one source, feed and period):
//                     BASE-<key>-<source>-f<feed>-T<period>-<scalar>.ext, where <key> is the
//                     curve's name, or the toolpath file's stem for the runs of a file of
//                     several segments (one trace for all of them), and <source> the run's
//                     source_name (a plug-in's own name); a name already taken gets -2, -3.
//   --geometry BASE   one curve: BASE. Several: BASE-<curve key>.ext.
// Keys are unique within a plan (a repeated name gets -2, -3, ...) and safe as file-name
// parts (no '/', no control characters, never "." or "..").

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "nurbs_verify/run_plan.hpp"

namespace nurbs_verify {

/// `name` as a file-name part: '/', '\\' and control characters become '_', and "", "."
/// or ".." becomes "_".
std::string file_name_part(const std::string& name);

class OutputNames {
 public:
  /// Empty bases write no trace or geometry.
  OutputNames(const RunPlan& plan, std::string trace_base, std::string geometry_base);

  /// The trace file of a run ("" without --trace).
  std::string trace(const PlannedRun& run) const;
  /// Every file the plan's runs (RunPlan::runs()) and curves will write, with its option
  /// (traces once each, then geometry).
  std::vector<std::pair<std::string, std::string>> all_files() const;
  /// The geometry file of a curve ("" without --geometry).
  std::string geometry(const RunPlace& place) const;

 private:
  const RunPlan* plan_;
  std::string trace_base_, geometry_base_;
  std::map<std::size_t, std::string> trace_by_run_;   ///< by the run's index in the plan
  std::vector<std::string> file_keys_;                ///< per file: its trace key (several segments)
  std::vector<std::vector<std::string>> curve_keys_;  ///< per file, per segment
};

}  // namespace nurbs_verify
