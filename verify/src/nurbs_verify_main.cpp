// nurbs-verify: runs interpolators (core variants, batched lanes, plug-ins) on curve files and
// measures every period against the independent 50-digit reference; with --recorded, a
// controller's stream instead. Exit codes: 0 pass, 1 a gate (--max-*) failed or a run did not
// finish, 2 bad input.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "allocation_counter.hpp"
#include "nurbs/batched.hpp"
#include "nurbs_io/tool_stdout.hpp"
#include "nurbs_verify/plan_output.hpp"
#include "nurbs_verify/run_output.hpp"
#include "nurbs_verify/stream_output.hpp"
#include "nurbs_verify/sweep.hpp"
#include "verify_options.hpp"

namespace {

constexpr int kExitGateFailed = 1;
constexpr int kExitBadInput = 2;

/// A progress line on stderr when it is a terminal, cleared when a run is done.
nurbs_verify::PlanProgress terminal_progress() {
  if (isatty(STDERR_FILENO) == 0) return {};
  return [](const std::string& label, std::size_t done, std::size_t n) {
    std::fprintf(stderr, "\r%s: %zu/%zu steps   ", label.c_str(), done, n);
    if (done == n) std::fprintf(stderr, "\r%*s\r", 79, "");
  };
}

/// Every failure of the call, one line each with the run it is of (none for the stream's own).
struct Failure {
  const nurbs_verify::PlannedRun* run = nullptr;
  std::string what;
};

std::vector<Failure> all_failures(const nurbs_verify::VerifyOptions& o, const nurbs_verify::PlanResults& results) {
  std::vector<Failure> out;
  for (const auto& r : results.runs)
    for (auto& failure : nurbs_verify::run_failures(r.run, o.gates)) out.push_back({&r, std::move(failure)});
  if (results.stream)
    for (auto& failure : nurbs_verify::stream_failures(*results.stream, o.max_contour_error_mm))
      out.push_back({nullptr, std::move(failure)});
  return out;
}

/// Every gate failure, with the command that replays its run alone (what nurbs-merge lists).
nlohmann::json failures_json(const nurbs_verify::VerifyOptions& o, const std::vector<Failure>& failures) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& f : failures) {
    if (!f.run) {
      out.push_back({{"what", f.what}});
      continue;
    }
    out.push_back({{"run_index", f.run->index},
                   {"run", nurbs_verify::describe_run(f.run->run)},
                   {"what", f.what},
                   {"replay", o.command + " --run " + std::to_string(f.run->index)}});
  }
  return out;
}

/// Every output the options ask for.
void write_outputs(const nurbs_verify::VerifyOptions& o, const nurbs_verify::RunPlan& plan,
                   const nurbs_verify::PlanResults& results, const nurbs_verify::OutputNames& names,
                   const std::vector<Failure>& failures, double wall_s) {
  std::vector<nurbs_verify::VerifiedRun> measured;  // the table's and the Markdown's
  if (!o.quiet || !o.markdown_out.empty())
    for (const auto& r : results.runs) measured.push_back(r.run);
  if (!o.quiet) {
    nurbs_verify::print_table(nurbs_io::tool_cout(), measured);  // never where a plug-in prints
    nurbs_verify::print_motion(nurbs_io::tool_cout(), measured);
    if (results.stream) nurbs_verify::print_stream_summary(nurbs_io::tool_cout(), *results.stream, plan);
  }
  if (!o.markdown_out.empty()) {
    std::ostringstream md;
    nurbs_verify::print_markdown(md, measured);
    nurbs_verify::write_text(o.markdown_out, md.str(), "--markdown");
  }
  if (!o.trace_out.empty()) {
    if (results.stream)
      nurbs_verify::write_stream_trace(o.trace_out, plan.stream->stream, *results.stream);
    else if (const auto written = nurbs_verify::write_traces(results.runs, names); written.size() > 1 && !o.quiet)
      std::cerr << "nurbs-verify: --trace " << o.trace_out << ": " << written.size() << " files, " << written.front()
                << " to " << written.back() << " (each run's trace_file in the JSON)\n";
  }
  if (!o.json_out.empty()) {
    nlohmann::json doc;
    nurbs_verify::RunJsonHook hook;
    if (results.stream) {
      nurbs_verify::add_stream_json(doc, plan, *results.stream);
      hook = [&](std::size_t i, nlohmann::json& j) {
        if (i < results.stream->segments.size()) add_stream_run_json(j, i, *results.stream, o.trace_out);
      };
    }
    doc["failures"] = failures_json(o, failures);
    doc["shard"] = nurbs_verify::shard_record("nurbs-verify", o.command, o.selection.shard, o.threads, wall_s,
                                              nurbs_verify::process_cpu_seconds());
    doc["runs_total"] = plan.run_count();
    nurbs_verify::write_results_json(o.json_out, plan, results.runs, names, std::move(doc), hook);
  }
}

/// Exit 1 if anything failed, each failure one line on stderr.
int gate(const nurbs_verify::RunPlan& plan, const std::vector<Failure>& failures) {
  for (const auto& f : failures)
    std::cerr << "nurbs-verify: FAIL " << (f.run ? nurbs_verify::describe_run(f.run->run) : plan.stream->stream.path)
              << ": " << f.what << "\n";
  return failures.empty() ? 0 : kExitGateFailed;
}

}  // namespace

int main(int argc, char** argv) {
  nurbs_verify::VerifyOptions options;
  if (const auto exit_code = nurbs_verify::parse_verify_options(argc, argv, options)) return *exit_code;
  try {
    options.request.settings.keep_records = !options.trace_out.empty();  // else memory bounded, whatever the run
    options.request.count_allocations = &nurbs_testing::thread_allocations;
    const nurbs_verify::RunPlan plan = nurbs_verify::make_plan(options.request);
    const nurbs_verify::OutputNames names(plan, options.trace_out, options.geometry_out);
    nurbs_verify::refuse_colliding_outputs(plan, names, options.json_out, options.markdown_out);
    if (!options.geometry_out.empty()) nurbs_verify::write_geometries(plan, names, options.geometry_samples);
    if (plan.batched_lanes)
      std::fprintf(stderr, "nurbs-verify: batched: %s, %zu lanes of double\n", nurbs::batched_target_name(),
                   nurbs::batched_lane_width());
    const auto t0 = std::chrono::steady_clock::now();
    if (options.selection.only_run && *options.selection.only_run >= plan.run_count())
      throw nurbs_verify::PlanError("--run " + std::to_string(*options.selection.only_run) +
                                    ": the plan has runs 0 to " + std::to_string(plan.run_count() - 1));
    const auto results = nurbs_verify::execute(plan, options.threads, terminal_progress(), options.selection);
    const auto failures = all_failures(options, results);
    write_outputs(options, plan, results, names, failures,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return gate(plan, failures);
  } catch (const nurbs_verify::OutputError& e) {
    std::cerr << "nurbs-verify: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const nurbs_io::CurveFileError& e) {
    std::cerr << "nurbs-verify: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {  // PlanError, RecordedError, and settings the core refuses
    std::cerr << "nurbs-verify: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "nurbs-verify: run failed: " << e.what() << "\n";
    return kExitGateFailed;
  }
}
