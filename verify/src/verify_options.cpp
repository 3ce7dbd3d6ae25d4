#include "verify_options.hpp"
#include "nurbs_io/list_options.hpp"
#include "nurbs_io/whole_number_option.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

namespace nurbs_verify {
namespace {

constexpr int kExitBadInput = 2;

/// Every value finite and > 0, else PlanError naming the option, the item and the unit.
void require_positive(const std::vector<double>& values, const char* option, const char* unit) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]) || !(values[i] > 0)) {
      std::ostringstream os;
      os << option << ": value " << values[i] << (values.size() > 1 ? " (item " + std::to_string(i) + ")" : "")
         << " must be a finite number > 0 (" << unit << ")";
      throw PlanError(os.str());
    }
}

/// A given optional value finite and > 0.
void require_positive(const std::optional<double>& value, const char* option, const char* unit) {
  if (value) require_positive(std::vector<double>{*value}, option, unit);
}

/// A value as typed, not std::to_string's six decimals (-1e-09, not -0.000000).
std::string shortest(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// lookahead's start or end feed: finite, >= 0 and not above any commanded feed.
void require_boundary_feed(const std::optional<double>& value, const char* option, const std::vector<double>& feeds) {
  if (!value) return;
  if (!std::isfinite(*value) || *value < 0)
    throw PlanError(std::string(option) + ": must be a finite number >= 0 mm/s (got " + shortest(*value) + ")");
  for (double feed : feeds)
    if (*value > feed)
      throw PlanError(std::string(option) + ": " + shortest(*value) + " mm/s is above --feed " + shortest(feed));
}

std::vector<CoreScalar> scalars_of(const std::vector<std::string>& names) {
  std::vector<CoreScalar> out;
  for (const auto& s : names) {
    if (s == "double")
      out.push_back(CoreScalar::kDouble);
    else if (s == "float")
      out.push_back(CoreScalar::kFloat);
    else
      throw PlanError("--scalar: unknown scalar type '" + s + "' (double, float)");
  }
  return out;
}

/// A number as written: CLI11 reads "" as 0, so an empty or partial value is refused here.
const CLI::Validator kNumberText(
    [](std::string& v) -> std::string {
      char* end = nullptr;
      std::strtod(v.c_str(), &end);
      if (v.empty()) return "an empty value is no number";
      if (end != v.c_str() + v.size()) return "'" + v.substr(0, 40) + "' is not a number";
      return "";
    },
    "NUMBER");

/// The options whose presence matters (not only their value).
struct GivenValues {
  std::optional<double> chord_tol, max_chord, max_fluct, accel, jerk, normal_accel, start_feed, end_feed;
  std::optional<double> coverage_tol, max_contour, plugin_time_limit, plugin_run_limit;
  std::optional<double> axis_vel, axis_accel, axis_jerk;
  std::string ini;
  std::vector<std::string> scalars;
  std::vector<std::string> columns;
  std::string format, stream_file, reference = "certified", interpreter = "suite";
  std::optional<std::string> shard;  ///< given, if only as --shard '' (which is no shard: refused)
};

/// What runs: the curves, the interpolators, their feeds and periods.
void add_source_options(CLI::App& app, PlanRequest& r, GivenValues& g) {
  app.add_option("--curve", r.curve_files,
                 "Curve or toolpath file(s): curve JSON (data/README.md), G-code programs (.nc .ngc .tap .gcode "
                 ".cnc: lines G1, arcs and helices G2/G3, NURBS blocks Fanuc G06.2, LinuxCNC G6.2, G5.2; LinuxCNC's "
                 "dialect through --interpreter rs274), DXF splines (.dxf). A file of several curves or moves is a "
                 "path: its segments run in order, and the JSON gives totals. With --recorded, the one program the "
                 "stream was to follow")
      ->required()
      ->delimiter(',');
  app.add_option("--format", g.format, "Read every --curve file as json, gcode or dxf, whatever its extension");
  app.add_option("--interpreter", g.interpreter,
                 "Who reads G-code programs: suite (default: the suite's reader, full precision) or rs274 "
                 "(LinuxCNC's own interpreter, linuxcnc-uspace's: O-word subroutines and loops, parameters, "
                 "expressions, canned cycles, cutter compensation; its moves to 4 decimals)")
      ->check(CLI::IsMember({"suite", "rs274"}));
  app.add_option("--variant", r.variant_names,
                 "Interpolator(s): " + nurbs::variant_names() +
                     " (lookahead is jerk-limited and needs --accel and --jerk), batched (SIMD lanes, one per curve x "
                     "feed x period), all (every scalar variant but lookahead), or plugin:PATH.so[:NAME] (as --plugin)")
      ->delimiter(',');
  app.add_option("--plugin", r.plugin_specs,
                 "An interpolator compiled against nurbs_interp/plugin.h, PATH.so[:NAME] (NAME: one of the "
                 "library's interpolators, else its default); repeat it for several");
  app.add_option("--feed", r.feeds_mm_s,
                 "Commanded feed(s) V_c, mm/s (default: each G-code move at its program's F; a curve file needs it)")
      ->delimiter(',')
      ->check(kNumberText);
  app.add_option("--period", r.periods_s,
                 "Interpolation period(s) T, s, e.g. 0.001 = 1 ms (required but with --recorded, where it defaults "
                 "to the stream's t column)")
      ->delimiter(',')
      ->check(kNumberText);
}

/// --recorded and what only a stream has.
void add_stream_options(CLI::App& app, GivenValues& g) {
  app.add_option("--recorded", g.stream_file,
                 "Measure this position stream of a controller against the --curve program instead of running an "
                 "interpolator: CSV with a header (x,y,z; optional t in s and line = program line), or a table "
                 "without one read through --columns (halsampler's). Every NURBS segment is matched with its samples");
  app.add_option("--columns", g.columns,
                 "--recorded: names of the stream's columns when it has no header, e.g. tag,x,y,z,v,line,type (x, y, "
                 "z, t, line are read; other names are skipped)")
      ->delimiter(',');
  app.add_option("--coverage-tol", g.coverage_tol,
                 "--recorded: arc of each segment's start and end the stream may leave uncovered, mm (default 2 "
                 "periods at the feed; a controller that blends moves leaves the curve early)")
      ->check(kNumberText);
  app.add_option("--max-contour-error", g.max_contour,
                 "--recorded: exit 1 if any sample's contour error exceeds this, mm")
      ->check(kNumberText);
  app.add_option("--ini", g.ini,
                 "--recorded: a LinuxCNC INI whose [AXIS_X|Y|Z] MAX_VELOCITY, MAX_ACCELERATION (and MAX_JERK) the "
                 "stream's axes are held to: exit 1 above one, naming the axis and sample");
  app.add_option("--axis-max-vel", g.axis_vel, "--recorded: every axis' velocity limit, mm/s (over --ini's)")
      ->check(kNumberText);
  app.add_option("--axis-max-accel", g.axis_accel, "--recorded: every axis' acceleration limit, mm/s^2 (over --ini's)")
      ->check(kNumberText);
  app.add_option("--axis-max-jerk", g.axis_jerk, "--recorded: every axis' jerk limit, mm/s^3 (over --ini's)")
      ->check(kNumberText);
}

/// The settings a run is planned and judged under: tolerances, motion limits, the gates.
void add_limit_options(CLI::App& app, VerifyOptions& o, GivenValues& g) {
  app.add_option("--chord-tol", g.chord_tol,
                 "Chord tolerance e_max, mm: limits chord-limited's feed (required by it) and counts steps over it "
                 "for every variant")
      ->check(kNumberText);
  app.add_option("--scalar", g.scalars, "Scalar type(s) the core runs in: double, float (default double)")
      ->delimiter(',');
  app.add_option(
         "--reference", g.reference,
         "The reference tier that measures the steps: certified (default; every figure an enclosure in "
         "double intervals, its ends in the JSON as KEY_lo and KEY_hi) or mp50 (the 50-digit tier it is "
         "cross-checked with, docs/reference.md). --recorded: the samples' feet and contour errors and the steps "
         "between them by it")
      ->check(CLI::IsMember({"certified", "mp50"}));
  app.add_option("--max-chord-error", g.max_chord, "Exit 1 if any step's chord error exceeds this, mm")
      ->check(kNumberText);
  app.add_option("--max-feed-fluctuation", g.max_fluct,
                 "Exit 1 if any full step's |arc/(V T) - 1| exceeds this (dimensionless)")
      ->check(kNumberText);
  app.add_option("--accel", g.accel,
                 "A_max, tangential acceleration, mm/s^2: lookahead plans under it (required by it) and its run "
                 "fails (exit 1) if any period's exceeds gates::kAccelLimitFactor (1.01) A_max")
      ->check(kNumberText);
  app.add_option("--jerk", g.jerk,
                 "J_max, tangential jerk, mm/s^3: lookahead plans under it (required by it) and its run fails if any "
                 "period's exceeds gates::kJerkLimitFactor (1.05) J_max")
      ->check(kNumberText);
  app.add_option("--normal-accel", g.normal_accel,
                 "A_n,max, normal acceleration, mm/s^2: lookahead's feed limit sqrt(A_n rho); its run fails above "
                 "gates::kNormalAccelLimitFactor (1.01) A_n,max")
      ->check(kNumberText);
  app.add_option("--start-feed", g.start_feed, "lookahead: feed at the start, mm/s (default 0)")->check(kNumberText);
  app.add_option("--end-feed", g.end_feed, "lookahead: feed at the end, mm/s (default 0)")->check(kNumberText);
  app.add_option("--max-periods", o.request.settings.max_periods,
                 "Most periods one run may take (default 20000000); a run whose estimate from the control "
                 "polygon's length, L / (V T), is above it is refused before it starts; with --recorded, the most "
                 "samples a stream may have")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 40));
  app.add_option("--max-mp50-seconds", o.request.settings.max_mp50_seconds,
                 "--reference mp50: most seconds a run's 50-digit work may take by its estimate (default 600; "
                 "about 25 ms a knot span and 0.26 ms a period on a 2-core VM); a run over it is refused before "
                 "it starts")
      ->check(CLI::Range(1e-3, 1e9));
}

/// What is written.
void add_output_options(CLI::App& app, VerifyOptions& o) {
  app.add_option("--json", o.json_out,
                 "Write the metrics as JSON to this file ({\"runs\": [...]}, docs/nurbs-verify.md)");
  app.add_option("--trace", o.trace_out,
                 "Write a per-period CSV (k,u_start,u_end,x,y,z,feed_mm_s,arc_mm,chord_mm,segment, then the "
                 "enclosures arc_mm_lo,arc_mm_hi,chord_mm_lo,chord_mm_hi and the tier that decided them); with "
                 "several runs, one file each, named after the run. --recorded: one per-sample CSV "
                 "(k,x,y,z,u_foot,contour_mm,arc_mm,chord_mm,feed_mm_s,segment,state: path, between passes or off, "
                 "step_mm: the stream's own step, then contour_mm_lo,contour_mm_hi,arc_mm_lo,arc_mm_hi,chord_mm_lo,"
                 "chord_mm_hi,tier)");
  app.add_option("--markdown", o.markdown_out, "Write the table as Markdown to this file");
  app.add_option("--geometry", o.geometry_out,
                 "Write the curve itself as CSV (u,x,y,z,curvature_per_mm,speed_mm_per_u; --geometry-samples + knots, "
                 "from the reference); with several curves, one file each, named after the curve");
  app.add_option("--geometry-samples", o.geometry_samples, "Parameter samples in --geometry (default 4000)")
      ->check(CLI::Range(2, 10000000));
  app.add_flag("--quiet", o.quiet, "No table on stdout");
}

/// How the call runs: threads, a shard or one run of the plan, plug-ins isolated.
void add_execution_options(CLI::App& app, VerifyOptions& o, GivenValues& g) {
  app.add_option("--threads", o.threads, "Threads measuring steps (default: all hardware threads; at most 1024)")
      ->check(CLI::Range(0u, 1024u));
  app.add_option(
      "--shard", g.shard,
      "Run shard K of N (K from 0) of the runs, for nurbs-merge: unit u (a file's runs of one variant, feed, "
      "period and scalar) goes to shard u mod N");
  app.add_option("--run", o.selection.only_run, "Run only the run of this index (run_index in the JSON): a replay")
      ->check(nurbs_io::kWholeNumber);
  app.add_option("--plugin-time-limit", g.plugin_time_limit,
                 "Seconds one call of a plug-in may take (default 10, gates::kPluginCallTimeLimitS): beyond, the run "
                 "fails naming the call and period, and the next run goes on")
      ->check(kNumberText);
  app.add_option("--plugin-run-limit", g.plugin_run_limit,
                 "Seconds a plug-in's whole run may take (default 600, gates::kPluginRunTimeLimitS); after 1 s a run "
                 "whose pace would need longer for its estimated periods is stopped, with the estimate")
      ->check(kNumberText);
  app.add_flag("--isolate", o.request.isolate,
               "Run each plug-in (--plugin) in a child process: a crash is reported with its signal and period, and "
               "the next run goes on");
}

void add_options(CLI::App& app, VerifyOptions& o, GivenValues& g) {
  add_source_options(app, o.request, g);
  add_stream_options(app, g);
  add_limit_options(app, o, g);
  add_output_options(app, o);
  add_execution_options(app, o, g);
}

/// The axes' limits: the INI's, then each --axis-max-* for all three axes over them.
AxisLimits axis_limits_of(const GivenValues& g) {
  AxisLimits limits;
  if (!g.ini.empty()) {
    try {
      limits = read_ini_axis_limits(g.ini);
    } catch (const AxisLimitsError& e) {
      throw PlanError(std::string("--ini: ") + e.what());
    }
  }
  const auto set = [&](const std::optional<double>& v, std::array<std::optional<double>, 3>& slot, const char* name) {
    if (!v) return;
    slot = {v, v, v};
    limits.source = limits.source.empty() ? name : limits.source + ", " + name;
  };
  set(g.axis_vel, limits.velocity_mm_s, "--axis-max-vel");
  set(g.axis_accel, limits.accel_mm_s2, "--axis-max-accel");
  set(g.axis_jerk, limits.jerk_mm_s3, "--axis-max-jerk");
  return limits;
}

/// --recorded: the options of a run source that computes (variants, plug-ins, scalars, lookahead's
/// boundary feeds, shards) have no meaning beside a stream; one program, one feed, one period.
void apply_recorded(const GivenValues& g, VerifyOptions& o) {
  PlanRequest& r = o.request;
  const auto refuse = [](bool given, const std::string& what) {
    if (given) throw PlanError("--recorded: " + what);
  };
  refuse(!r.variant_names.empty() || !r.plugin_specs.empty(),
         "--variant and --plugin name interpolators to run; a stream is measured as it was recorded");
  refuse(!g.scalars.empty(), "--scalar: a stream is the controller's, in no scalar of the suite's");
  refuse(g.start_feed || g.end_feed || g.normal_accel || r.isolate,
         "--start-feed, --end-feed, --normal-accel and --isolate are a planner's or a plug-in's");
  refuse(g.shard.has_value() || o.selection.only_run.has_value(), "--shard and --run: one stream is measured whole");
  refuse(r.curve_files.size() != 1, "one --curve program (got " + std::to_string(r.curve_files.size()) + ")");
  refuse(r.feeds_mm_s.size() > 1, "one --feed (the stream ran at one)");
  refuse(r.periods_s.size() > 1, "one --period (the stream's servo period)");
  refuse(g.jerk && !g.accel, "--jerk needs --accel (the jerk-limited time bound is under both)");
  RecordedRequest rec;
  rec.stream_file = g.stream_file;
  rec.columns = g.columns;
  if (!r.periods_s.empty()) rec.period_s = r.periods_s[0];
  if (!r.feeds_mm_s.empty()) rec.feed_mm_s = r.feeds_mm_s[0];
  rec.coverage_gap_mm = g.coverage_tol;
  rec.axis_limits = axis_limits_of(g);
  r.stream = rec;
  r.feeds_mm_s.clear();
  r.periods_s.clear();
  o.max_contour_error_mm = g.max_contour;
}

/// Without --recorded: an interpolator, its feeds and periods; none of the stream's options.
void apply_interpolated(const GivenValues& g, VerifyOptions& o) {
  PlanRequest& r = o.request;
  if (r.variant_names.empty() && r.plugin_specs.empty())
    throw PlanError("--variant or --plugin is required (or --recorded STREAM to measure a controller's stream)");
  if (r.periods_s.empty()) throw PlanError("--period is required");
  if (!g.columns.empty() || g.coverage_tol || g.max_contour || !g.ini.empty() || g.axis_vel || g.axis_accel ||
      g.axis_jerk)
    throw PlanError(
        "--columns, --coverage-tol, --max-contour-error, --ini and --axis-max-* describe a stream: they need "
        "--recorded");
  r.scalars = scalars_of(g.scalars.empty() ? std::vector<std::string>{"double"} : g.scalars);
}

/// Checks the values and fills the request's settings and the gates.
void apply(const GivenValues& g, VerifyOptions& o) {
  PlanRequest& r = o.request;
  require_positive(g.coverage_tol, "--coverage-tol", "mm");
  require_positive(g.plugin_time_limit, "--plugin-time-limit", "s");
  if (g.plugin_time_limit) o.request.settings.plugin_call_time_limit_s = *g.plugin_time_limit;
  require_positive(g.plugin_run_limit, "--plugin-run-limit", "s");
  if (g.plugin_run_limit) o.request.settings.plugin_run_time_limit_s = *g.plugin_run_limit;
  require_positive(g.max_contour, "--max-contour-error", "mm");
  require_positive(g.axis_vel, "--axis-max-vel", "mm/s");
  require_positive(g.axis_accel, "--axis-max-accel", "mm/s^2");
  require_positive(g.axis_jerk, "--axis-max-jerk", "mm/s^3");
  require_positive(r.feeds_mm_s, "--feed", "mm/s");
  require_positive(r.periods_s, "--period", "s");
  require_positive(g.chord_tol, "--chord-tol", "mm");
  require_positive(g.max_chord, "--max-chord-error", "mm");
  require_positive(g.max_fluct, "--max-feed-fluctuation", "dimensionless");
  require_positive(g.accel, "--accel", "mm/s^2");
  require_positive(g.jerk, "--jerk", "mm/s^3");
  require_positive(g.normal_accel, "--normal-accel", "mm/s^2");
  if (g.shard) {
    if (o.selection.only_run) throw PlanError("--shard and --run: a replay of one run is no shard");
    try {
      o.selection.shard = parse_shard(*g.shard);
    } catch (const SweepError& e) {
      throw PlanError(e.what());
    }
  }
  require_boundary_feed(g.start_feed, "--start-feed", r.feeds_mm_s);
  require_boundary_feed(g.end_feed, "--end-feed", r.feeds_mm_s);
  if (!g.format.empty()) {
    r.format = nurbs_io::parse_toolpath_format(g.format);
    if (!r.format) throw PlanError("--format: unknown format '" + g.format + "' (json, gcode, dxf, rs274)");
  }
  if (g.interpreter == "rs274") {
    if (r.format && *r.format != nurbs_io::ToolpathFormat::kGcode && *r.format != nurbs_io::ToolpathFormat::kRs274)
      throw PlanError("--interpreter rs274 reads G-code: not with --format " + g.format);
    r.format = nurbs_io::ToolpathFormat::kRs274;
  }
  RunSettings& s = r.settings;
  s.chord_tol_mm = g.chord_tol;
  s.max_accel_mm_s2 = g.accel.value_or(0);
  s.max_jerk_mm_s3 = g.jerk.value_or(0);
  s.normal_accel_mm_s2 = g.normal_accel.value_or(0);
  s.start_feed_mm_s = g.start_feed.value_or(0);
  s.end_feed_mm_s = g.end_feed.value_or(0);
  s.reference = g.reference == "mp50" ? ReferenceTier::kMp50 : ReferenceTier::kCertified;
  o.gates = {g.max_chord, g.max_fluct};
  if (g.stream_file.empty())
    apply_interpolated(g, o);
  else
    apply_recorded(g, o);
}

}  // namespace

std::optional<int> parse_verify_options(int argc, char** argv, VerifyOptions& out) {
  CLI::App app{
      "nurbs-verify: run NURBS interpolators period by period and measure every step against an independent\n"
      "certified reference (true arc length, exact chord error, evaluation error, each enclosed); or, with\n"
      "--recorded, a controller's position stream against the program it was to follow (per sample the\n"
      "contour error).\n"
      "Lists take commas or repeats (--feed 30,60,100); every combination of curve x variant x feed x period x\n"
      "scalar is one run. Exit codes: 0 pass, 1 a --max-* gate failed or a run did not finish, 2 bad input."};
  app.get_formatter()->column_width(34);
  GivenValues given;
  add_options(app, out, given);
  try {
    nurbs_io::refuse_empty_list_items(app, argc, argv);
    app.parse(argc, argv);
    apply(given, out);
    out.command = sweep_command("nurbs-verify", argc, argv, {"--shard", "--json", "--threads", "--run"}, {"--quiet"});
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "nurbs-verify: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  } catch (const PlanError& e) {
    std::cerr << "nurbs-verify: " << e.what() << "\n";
    return kExitBadInput;
  }
  return std::nullopt;
}

}  // namespace nurbs_verify
