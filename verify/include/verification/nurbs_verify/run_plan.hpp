#pragma once
// What one nurbs-verify call runs, with the structure it was asked in: toolpath files, each
// a list of curve segments, times sources (variants x scalars, plug-ins, batched lanes) x
// feeds x periods; or one program against a recorded stream, its segments the runs. Runs keep
// their place in it (file, segment), so grouping a path's segments never goes through names.
// RunPlan::runs() is the one list of a plan's runs: executing, counting, naming every output
// and sharding all iterate it.

#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "nurbs_io/position_stream.hpp"
#include "nurbs_io/toolpath.hpp"
#include "nurbs_plugin/host.hpp"
#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/recorded.hpp"
#include "nurbs_verify/sweep.hpp"

namespace nurbs_verify {

/// Bad input found while building or running a plan (exit 2): one line naming the option,
/// file or value.
struct PlanError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// --recorded: the stream to measure against the one program, and how to read it.
struct RecordedRequest {
  std::string stream_file;
  std::vector<std::string> columns;       ///< --columns: the names of a headerless table's columns
  std::optional<double> period_s;         ///< --period: else the stream's t column
  std::optional<double> feed_mm_s;        ///< --feed: else each segment's F word
  std::optional<double> coverage_gap_mm;  ///< --coverage-tol
  AxisLimits axis_limits;                 ///< --ini, --axis-max-vel, --axis-max-accel, --axis-max-jerk
};

/// What the command line asked for, before any file is read.
struct PlanRequest {
  std::vector<std::string> curve_files;
  std::optional<nurbs_io::ToolpathFormat> format;  ///< every file read as this; default by extension
  std::vector<std::string> variant_names;          ///< names, "batched", "all" or "plugin:PATH.so[:NAME]"
  std::vector<std::string> plugin_specs;           ///< --plugin PATH.so[:NAME]
  std::vector<double> feeds_mm_s, periods_s;
  std::vector<CoreScalar> scalars;
  /// chord tolerance and lookahead's motion limits; feed and period unset.
  RunSettings settings;
  bool isolate = false;                   ///< --isolate: plug-ins run in a child process each
  std::optional<RecordedRequest> stream;  ///< --recorded: the stream is the one source
  /// The calling thread's heap allocations (allocation_counter.hpp): a plug-in's steps are
  /// counted with it; null: not counted.
  std::size_t (*count_allocations)() noexcept = nullptr;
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

/// One run of a plan: where it sits, how it is run, its index in the whole plan's run order
/// (the same whichever shard runs it) and the unit it is sharded with (a file's runs of one
/// source, feed and period, so that a toolpath's segments and totals stay in one shard).
struct RunSpec {
  RunPlace place;
  RunConfig config;
  std::size_t index = 0, unit = 0;
};

/// A recorded plan's stream, read, and how its coverage is judged.
struct RecordedPlan {
  nurbs_io::PositionStream stream;
  RecordedSettings settings;
};

struct RunPlan {
  std::vector<PlannedFile> files;
  std::vector<nurbs::Variant> variants;  ///< scalar variants, in the order asked
  bool batched_lanes = false;            ///< also every segment x feed x period as a batched lane
  std::vector<std::shared_ptr<const nurbs_plugin::Plugin>> plugins;  ///< --plugin, loaded
  bool isolate = false;
  std::size_t (*count_allocations)() noexcept = nullptr;  ///< as PlanRequest's
  std::vector<double> feeds_mm_s, periods_s;
  /// No --feed: every segment runs at its program's F (feeds_mm_s holds one placeholder).
  bool program_feed = false;
  std::vector<CoreScalar> scalars;
  RunSettings settings;
  std::optional<RecordedPlan> stream;  ///< the one program's segments against this stream

  /// Every run, in the plan's order: for each segment, variants x feeds x periods x scalars,
  /// then each plug-in x feeds x periods; after every file, the batched lanes (segments x feeds
  /// x periods). A recorded plan: one run per segment of the program.
  std::vector<RunSpec> runs() const;
  std::size_t run_count() const { return runs().size(); }
  /// Segments over every file.
  std::size_t curve_count() const;
  const nurbs_io::LoadedCurve& curve(const RunPlace& place) const { return files[place.file].segments[place.segment]; }
};

/// A measured run, its place in the plan and its index in the whole plan's run order.
struct PlannedRun {
  RunPlace place;
  VerifiedRun run;
  std::size_t index = 0;
};

/// Which of the plan's runs a call executes: a shard of its run units (unit u goes to shard u
/// mod N), or only the run of one index (--run, a replay).
struct RunSelection {
  Shard shard;
  std::optional<std::size_t> only_run;
  bool takes(const RunSpec& run) const {
    return only_run ? run.index == *only_run : run.unit % shard.count == shard.index;
  }
};

/// Checks the request (each variant's needs, batched's scalar), loads the plug-ins and reads
/// every file and the stream. Throws PlanError.
RunPlan make_plan(const PlanRequest& request);

/// Progress of one run: ("[3/12] paper-table1 chord-limited 100 mm/s", steps measured,
/// steps in all); called from the calling thread.
using PlanProgress = std::function<void(const std::string&, std::size_t, std::size_t)>;

/// What a plan's execution measured: its runs in the plan's order and, for a recorded plan,
/// the stream's own record (segments matched, coverage, per-sample contour errors).
struct PlanResults {
  std::vector<PlannedRun> runs;
  std::optional<RecordedRun> stream;
};

/// Runs and measures the selected runs of the plan. threads = 0 uses every hardware thread.
/// Throws PlanError for settings a curve cannot run with (e.g. a start feed it cannot keep).
PlanResults execute(const RunPlan& plan, unsigned threads, const PlanProgress& progress = {},
                    const RunSelection& selection = {});

}  // namespace nurbs_verify
