#pragma once
// What only a recorded plan writes, beside what its runs (the matched segments) write like
// every run: the stream's own record in the JSON (samples, segments matched, coverage of each,
// contour errors over every sample), the per-sample trace, the summary lines, and the
// stream's own failures.

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nurbs_verify/recorded.hpp"
#include "nurbs_verify/run_plan.hpp"

namespace nurbs_verify {

/// Adds to a results JSON (write_results_json) the "recorded" object.
void add_stream_json(nlohmann::json& doc, const RunPlan& plan, const RecordedRun& recorded);
/// Adds to run `run`'s object its segment's coverage, the samples outside every segment and the trace file.
void add_stream_run_json(nlohmann::json& object, std::size_t run, const RecordedRun& recorded,
                         const std::string& trace);

/// CSV k,x,y,z,u_foot,contour_mm,arc_mm,chord_mm,feed_mm_s,segment, one row per sample
/// (segment 0 and empty measures outside every segment). Throws OutputError.
void write_stream_trace(const std::string& path, const nurbs_io::PositionStream& stream, const RecordedRun& recorded);

/// One line per matched segment (samples, how matched, contour errors, what is uncovered),
/// then the stream's totals.
void print_stream_summary(std::ostream& out, const RecordedRun& recorded, const RunPlan& plan);

/// What fails the stream beyond its runs' own failures, one line each: segments no sample ran,
/// coverage, a foot moving back, and contour errors over --max-contour-error.
std::vector<std::string> stream_failures(const RecordedRun& recorded, std::optional<double> max_contour_error_mm);

}  // namespace nurbs_verify
