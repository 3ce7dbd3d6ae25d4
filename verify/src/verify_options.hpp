#pragma once
// nurbs-verify's command line: every option, its checks, and the PlanRequest it makes.

#include <optional>
#include <string>

#include "nurbs_verify/run_gates.hpp"
#include "nurbs_verify/run_plan.hpp"

namespace nurbs_verify {

struct VerifyOptions {
  PlanRequest request;
  GateLimits gates;
  std::optional<double> max_contour_error_mm;  ///< --max-contour-error (--recorded)
  std::string json_out, trace_out, markdown_out, geometry_out;
  int geometry_samples = 4000;
  unsigned threads = 0;  ///< 0: every hardware thread
  bool quiet = false;
  RunSelection selection;  ///< --shard K/N or --run I
  std::string command;     ///< the sweep's command (sweep.hpp), the same for each of its shards
};

/// Parses and checks the command line. Returns the exit code when the call ends here
/// (--help: 0; a bad option or value: 2, after one line on stderr), else nothing.
std::optional<int> parse_verify_options(int argc, char** argv, VerifyOptions& out);

}  // namespace nurbs_verify
