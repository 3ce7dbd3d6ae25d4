#pragma once
// What a plan's runs write: the results JSON (each run with the files written beside it,
// totals per toolpath of several segments), the traces and the geometry CSVs, under the
// names OutputNames gives.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nurbs_io/output_file.hpp"
#include "nurbs_verify/output_files.hpp"
#include "nurbs_verify/run_plan.hpp"

namespace nurbs_verify {

/// An output that could not be written, or would destroy an input (exit 2).
using OutputError = nurbs_io::OutputError;

/// Throws OutputError, before anything is written, if an output of the call (--json,
/// --markdown, every trace and geometry file) resolves to an input (a curve file, the stream, a
/// plug-in) or to another output.
void refuse_colliding_outputs(const RunPlan& plan, const OutputNames& names, const std::string& json_out,
                              const std::string& markdown_out);

/// What a tool adds to run i's object in the results JSON (a recorded stream's coverage).
using RunJsonHook = std::function<void(std::size_t run, nlohmann::json& object)>;

/// Writes {"runs": [...], "paths": [...], "context": {...}} and `rest`'s keys to `path`, one run
/// at a time: a program of 10^5 moves as one document held 860 MB more than its runs ("paths"
/// only where a toolpath has several segments). Throws OutputError.
void write_results_json(const std::string& path, const RunPlan& plan, const std::vector<PlannedRun>& runs,
                        const OutputNames& names, nlohmann::json rest, const RunJsonHook& hook = {});

/// Writes every run's trace; the runs of one toolpath under one configuration share a
/// file, told apart by the segment column. Returns the files written, in the runs' order.
/// Throws OutputError.
std::vector<std::string> write_traces(const std::vector<PlannedRun>& runs, const OutputNames& names);

/// Writes every curve's geometry CSV (write_geometry). Throws OutputError.
void write_geometries(const RunPlan& plan, const OutputNames& names, int samples);

/// Writes `text` to `path`; Throws OutputError naming `option` if it cannot.
void write_text(const std::string& path, const std::string& text, const char* option);

}  // namespace nurbs_verify
