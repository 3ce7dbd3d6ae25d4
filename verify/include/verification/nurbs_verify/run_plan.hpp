#pragma once
// What one nurbs-verify call runs, with the structure it was asked in: toolpath files, each
// a list of curve segments, times variants x feeds x periods x scalars. Runs keep their
// place in it (file, segment), so grouping a path's segments never goes through names.

#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "nurbs_io/toolpath.hpp"
#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/plugin.hpp"
#include "nurbs_verify/sweep.hpp"

namespace nurbs_verify {

/// Bad input found while building or running a plan (exit 2): one line naming the option,
/// file or value.
struct PlanError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// What the command line asked for, before any file is read.
struct PlanRequest {
  std::vector<std::string> curve_files;
  std::optional<nurbs_io::ToolpathFormat> format;  ///< every file read as this; default by extension
  std::vector<std::string> variant_names;          ///< names, "batched" or "all"
  std::vector<double> feeds_mm_s, periods_s;
  std::vector<CoreScalar> scalars;
  /// chord tolerance and lookahead's motion limits; variant, feed, period, scalar unset.
  RunConfig settings;
  bool isolate = false;  ///< --isolate: plug-ins run in a child process each
};

/// One toolpath file as read: its segments in file order.
struct PlannedFile {
  std::string path;  ///< as given on the command line
  std::vector<nurbs_io::LoadedCurve> segments;
};

/// Where a run sits in its plan: file index and segment index (both from 0).
struct RunPlace {
  std::size_t file = 0, segment = 0;
};

struct RunPlan {
  std::vector<PlannedFile> files;
  std::vector<nurbs::Variant> variants;                ///< scalar variants, in the order asked
  bool batched = false;                                ///< also every segment x feed x period as a batched lane
  std::vector<std::shared_ptr<const Plugin>> plugins;  ///< --variant plugin:PATH[:NAME], loaded
  bool isolate = false;
  std::vector<double> feeds_mm_s, periods_s;
  std::vector<CoreScalar> scalars;
  RunConfig settings;

  /// Segments over every file.
  std::size_t curve_count() const;
  /// Runs the plan makes: segments x (variants x scalars + batched + plug-ins) x feeds x periods.
  std::size_t run_count() const;
  /// Kinds of run a segment has: variants x scalars, then each plug-in, then batched.
  std::size_t unit_kinds() const;
  /// Units the plan's runs fall into (files x kinds x feeds x periods; see RunSelection).
  std::size_t unit_count() const;
  const nurbs_io::LoadedCurve& curve(const RunPlace& place) const { return files[place.file].segments[place.segment]; }
};

/// A measured run, its place in the plan and its index in the whole plan's run order (the same
/// whichever shard runs it).
struct PlannedRun {
  RunPlace place;
  VerifiedRun run;
  std::size_t index = 0;
};

/// Which of the plan's runs a call executes: a shard of its run units (one file's runs of one
/// variant, feed, period and scalar, so that a toolpath's segments and its totals stay in one
/// shard; unit u goes to shard u mod N), or only the run of one index (--run, a replay).
struct RunSelection {
  Shard shard;
  std::optional<std::size_t> only_run;
  bool takes(std::size_t unit, std::size_t run) const {
    return only_run ? run == *only_run : unit % shard.count == shard.index;
  }
};

/// Checks the request (each variant's needs, batched's scalar) and reads every file.
/// Throws PlanError.
RunPlan make_plan(const PlanRequest& request);

/// Progress of one run: ("[3/12] paper-table1 chord-limited 100 mm/s", steps measured,
/// steps in all); called from the calling thread.
using PlanProgress = std::function<void(const std::string&, std::size_t, std::size_t)>;

/// Runs and measures every run of the plan: for each segment, variants x feeds x periods x
/// scalars, then the batched lanes. threads = 0 uses every hardware thread. Throws
/// PlanError for settings a curve cannot run with (e.g. a start feed it cannot keep).
std::vector<PlannedRun> execute(const RunPlan& plan, unsigned threads, const PlanProgress& progress = {},
                                const RunSelection& selection = {});

}  // namespace nurbs_verify
