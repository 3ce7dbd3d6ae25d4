#include "nurbs_verify/run_plan.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace nurbs_verify {
namespace {

/// "plugin:PATH.so[:NAME]" as --variant spells a plug-in: the spec after the prefix, else nothing.
std::optional<std::string> plugin_variant_spec(const std::string& name) {
  constexpr const char* kPrefix = "plugin:";
  if (name.rfind(kPrefix, 0) != 0) return std::nullopt;
  return name.substr(std::char_traits<char>::length(kPrefix));
}

/// The scalar variants a request names ("all" expands to kAllVariants); sets batched_lanes.
std::vector<nurbs::Variant> variants_of(const PlanRequest& request, bool& batched_lanes) {
  const bool has_tolerance = request.settings.chord_tol_mm.has_value();
  const bool has_limits = request.settings.max_accel_mm_s2 > 0 && request.settings.max_jerk_mm_s3 > 0;
  std::vector<nurbs::Variant> variants;
  for (const auto& name : request.variant_names) {
    if (plugin_variant_spec(name)) continue;  // loaded by make_plan
    if (name == "all") {
      variants.insert(variants.end(), nurbs::kAllVariants.begin(), nurbs::kAllVariants.end());
      continue;
    }
    if (name == "batched") {
      if (!has_tolerance) throw PlanError("--variant batched needs --chord-tol MM");
      batched_lanes = true;
      continue;
    }
    const auto v = nurbs::parse_variant(name);
    if (!v) throw PlanError("--variant: unknown variant '" + name + "' (" + nurbs::variant_names() + ", batched, all)");
    if (nurbs::variant_needs_motion_limits(*v) && !has_limits)
      throw PlanError("--variant " + name + " needs --accel MM_S2 and --jerk MM_S3");
    if (nurbs::variant_needs_chord_tolerance(*v) && !has_tolerance)
      throw PlanError("--variant " + name + " needs --chord-tol MM");
    variants.push_back(*v);
  }
  return variants;
}

/// A planner plug-in is held to the limits it keeps, and only to those: each it keeps must be
/// given (as lookahead's are), and one given that it does not keep would be a verdict on a
/// limit it never saw.
void refuse_unkept_limits(const nurbs_plugin::Plugin& p, const RunSettings& s) {
  if (!p.is_planner()) return;
  const auto refuse = [&](bool bad, const std::string& why) {
    if (bad) throw PlanError(p.path() + ": the planner " + p.name() + " " + why);
  };
  const std::uint32_t keeps = p.keeps();
  refuse((keeps & NURBS_PLUGIN_KEEPS_ACCEL) && !(s.max_accel_mm_s2 > 0), "keeps an acceleration limit: give --accel");
  refuse((keeps & NURBS_PLUGIN_KEEPS_JERK) && !(s.max_jerk_mm_s3 > 0), "keeps a jerk limit: give --jerk");
  refuse(!(keeps & NURBS_PLUGIN_KEEPS_ACCEL) && s.max_accel_mm_s2 > 0, "keeps no acceleration limit (--accel given)");
  refuse(!(keeps & NURBS_PLUGIN_KEEPS_JERK) && s.max_jerk_mm_s3 > 0, "keeps no jerk limit (--jerk given)");
  refuse(!(keeps & NURBS_PLUGIN_KEEPS_NORMAL_ACCEL) && s.normal_accel_mm_s2 > 0,
         "keeps no normal-acceleration limit (--normal-accel given)");
  refuse(!(keeps & NURBS_PLUGIN_KEEPS_END_FEEDS) && (s.start_feed_mm_s > 0 || s.end_feed_mm_s > 0),
         "keeps no start or end feed (--start-feed or --end-feed given)");
}

/// The plug-ins of --variant plugin:... and --plugin, in the order given, loaded.
std::vector<std::shared_ptr<const nurbs_plugin::Plugin>> plugins_of(const PlanRequest& request) {
  std::vector<std::string> specs;
  for (const auto& name : request.variant_names)
    if (const auto spec = plugin_variant_spec(name)) specs.push_back(*spec);
  specs.insert(specs.end(), request.plugin_specs.begin(), request.plugin_specs.end());
  std::vector<std::shared_ptr<const nurbs_plugin::Plugin>> out;
  try {
    // --isolate: not even its library's constructors run in this process.
    const auto loading = request.isolate ? nurbs_plugin::Loading::kInChildren : nurbs_plugin::Loading::kHere;
    for (const auto& spec : specs) out.push_back(nurbs_plugin::load_plugin(spec, loading));
    nurbs_plugin::refuse_shared_names(out);
  } catch (const nurbs_plugin::PluginError& e) {
    throw PlanError(e.what());
  }
  for (const auto& p : out) refuse_unkept_limits(*p, request.settings);
  return out;
}

std::string run_label(std::size_t index, std::size_t total, const std::string& curve, const RunConfig& c) {
  std::ostringstream os;
  os << "[" << index << "/" << total << "] " << curve << " " << source_name(c.source) << " " << c.feed_mm_s << " mm/s";
  return os.str();
}

/// A plug-in's run, checked period by period as it runs (nurbs_plugin/host.hpp) and measured as
/// the core's are (PeriodStream: chunks, memory bounded); its fault, if any, fails the run with
/// the periods up to it measured.
VerifiedRun run_plugin_verified(const RunPlan& plan, const RunSpec& spec, const ReferenceCurve& reference,
                                unsigned threads) {
  const nurbs_io::LoadedCurve& curve = plan.curve(spec.place);
  const RunConfig& cfg = spec.config;
  const nurbs_plugin::Plugin& plugin = *source_plugin(cfg.source);
  PeriodStream measured(curve, reference, cfg, threads);
  const nurbs_plugin::PluginRunSettings settings{
      {cfg.feed_mm_s, cfg.period_s, cfg.chord_tol_mm.value_or(0.0), cfg.max_accel_mm_s2, cfg.max_jerk_mm_s3,
       cfg.normal_accel_mm_s2, cfg.start_feed_mm_s, cfg.end_feed_mm_s},
      cfg.max_periods,
      cfg.plugin_call_time_limit_s,
      "nurbs-verify",
      plan.count_allocations,
      [&measured](const nurbs::Period<double>& p) { measured.add(p); },
      cfg.plugin_run_time_limit_s};
  nurbs_plugin::PluginRun run;  // what it printed on stdout is in it, kept out of the tool's output
  try {
    run = nurbs_plugin::run_plugin(plugin, curve, settings, plan.isolate);
  } catch (const nurbs_plugin::PluginError& e) {
    throw PlanError(curve.path + ": " + e.what());
  }
  VerifiedRun verified = measured.finish();
  if (run.fault) verified.period_faults.push_back({PeriodRule::kSourceContract, plugin.name() + ": " + *run.fault});
  verified.plugin_facts = PluginFacts{run.step_allocations, std::move(run.messages), run.message_count,
                                      run.printed.lines, std::move(run.printed.first)};
  return verified;
}

/// The selected batched lanes as lanes of one batched interpolator; each lane is then measured
/// like any other run. Lanes are independent: a lane's periods are those of its scalar twin
/// whichever lanes run beside it.
void execute_batched(const RunPlan& plan, const std::vector<const RunSpec*>& lanes, unsigned threads,
                     std::vector<PlannedRun>& out) {
  if (lanes.empty()) return;
  std::vector<const nurbs_io::LoadedCurve*> curves;
  std::vector<RunConfig> configs;
  for (const RunSpec* lane : lanes) curves.push_back(&plan.curve(lane->place)), configs.push_back(lane->config);
  std::vector<ReferenceCurve> references;
  std::vector<std::unique_ptr<PeriodStream>> measured;  // each lane folded as it runs, as a scalar run is
  for (std::size_t i = 0; i < lanes.size(); ++i) references.push_back(make_reference(*curves[i]));
  for (std::size_t i = 0; i < lanes.size(); ++i)
    measured.push_back(std::make_unique<PeriodStream>(*curves[i], references[i], configs[i], threads));
  run_batched(curves, configs, [&](std::size_t lane, const CommandedPeriod& p) { measured[lane]->add(p); });
  for (std::size_t i = 0; i < lanes.size(); ++i)
    out.push_back({lanes[i]->place, measured[i]->finish(), lanes[i]->index});
}

/// The 50-digit tier's pace on the 2-core CI VM, s: its whole-length quadrature of one knot span
/// (a 2,003-point cubic: 45.5 s), and one step's measure (the paper curve at 10 mm/s: 1.5 s).
constexpr double kMp50SecondsPerSpan = 0.025;
constexpr double kMp50SecondsPerPeriod = 2.6e-4;

std::size_t nonempty_spans(const nurbs_io::CurveData& curve) {
  std::size_t spans = 0;
  const auto p = static_cast<std::size_t>(curve.degree);
  for (std::size_t i = p; i + p + 1 < curve.knots.size(); ++i) spans += curve.knots[i + 1] > curve.knots[i];
  return spans;
}

/// Refuses, before the first period, a run whose estimate L / (V T) (L the control polygon's
/// length) is over its limit of periods: it could not end within it. Under --reference mp50,
/// one whose 50-digit work would take longer than --max-mp50-seconds, likewise.
void refuse_endless_runs(const RunPlan& plan) {
  const bool mp50 = plan.settings.reference == ReferenceTier::kMp50;
  for (const auto& file : plan.files)
    for (const auto& segment : file.segments) {
      const double spans = mp50 ? static_cast<double>(nonempty_spans(segment.data)) : 0;
      const double length = nurbs_io::control_polygon_length(segment.data.control_points);
      if (!std::isfinite(length))
        throw PlanError(file.path + ": " + segment.data.name +
                        ": the control polygon's length overflows a double (coordinates too large for a run)");
      for (double plan_feed : plan.feeds_mm_s)
        for (double period : plan.periods_s) {
          const double feed = plan.program_feed ? *segment.feed_mm_s : plan_feed;
          const double estimate = length / (feed * period);
          if (!(estimate <= static_cast<double>(plan.settings.max_periods))) {
            char line[400];
            std::snprintf(line, sizeof line,
                          "%s: %s at %g mm/s, T = %g s: about %.3g periods (control polygon %.6g mm / (V T)), over "
                          "the limit of %zu (--max-periods raises it)",
                          file.path.c_str(), segment.data.name.c_str(), feed, period, estimate, length,
                          plan.settings.max_periods);
            throw PlanError(line);
          }
          const double seconds = spans * kMp50SecondsPerSpan + estimate * kMp50SecondsPerPeriod;
          if (mp50 && !(seconds <= plan.settings.max_mp50_seconds)) {
            char line[400];
            std::snprintf(line, sizeof line,
                          "%s: %s at %g mm/s, T = %g s: --reference mp50 would take about %.3g s (%.0f knot spans, "
                          "%.3g periods), over --max-mp50-seconds %g (the certified tier measures it)",
                          file.path.c_str(), segment.data.name.c_str(), feed, period, seconds, spans, estimate,
                          plan.settings.max_mp50_seconds);
            throw PlanError(line);
          }
        }
    }
}

/// No --feed: every segment at its program's F, or refused naming the first move without one.
void use_program_feeds(RunPlan& plan) {
  for (const auto& file : plan.files)
    for (const auto& segment : file.segments)
      if (!segment.feed_mm_s)
        throw PlanError(segment.first_line > 0
                            ? "--feed is required: " + file.path + ":" + std::to_string(segment.first_line) +
                                  ": no F word before this move"
                            : std::string("--feed is required (a curve file has no feed of its own)"));
  plan.program_feed = true;
  plan.feeds_mm_s = {0.0};  // one placeholder: each run takes its segment's F
}

/// The recorded plan: the one program and its stream, each read, the settings checked.
void plan_recorded(const PlanRequest& request, RunPlan& plan) {
  const RecordedRequest& r = *request.stream;
  plan.stream.emplace();
  try {
    plan.stream->stream = nurbs_io::read_position_stream(r.stream_file, {r.columns, r.period_s});
  } catch (const nurbs_io::StreamError& e) {
    throw PlanError(e.what());
  }
  const RunSettings& s = request.settings;
  // A sample is a period to measure: a core run's cap holds (Cli.ARecordedStreamOverTheCapOrWithANonFiniteFigureFails).
  if (const std::size_t n = plan.stream->stream.samples.size(); n > s.max_periods)
    throw PlanError(r.stream_file + ": " + std::to_string(n) + " samples, over the limit of " +
                    std::to_string(s.max_periods) + " periods a run (--max-periods raises it)");
  RecordedSettings& rs = plan.stream->settings;
  rs = {r.feed_mm_s, s.chord_tol_mm, s.max_accel_mm_s2, s.max_jerk_mm_s3, r.coverage_gap_mm, s.keep_records};
  rs.reference = s.reference;
  rs.axis_limits = r.axis_limits;
}

}  // namespace

std::size_t RunPlan::curve_count() const {
  std::size_t n = 0;
  for (const auto& f : files) n += f.segments.size();
  return n;
}

std::vector<RunSpec> RunPlan::runs() const {
  std::vector<RunSpec> out;
  if (stream) {  // one run per segment of the one program, at its feed and the stream's period
    const RecordedSettings& rs = stream->settings;
    for (std::size_t s = 0; s < files[0].segments.size(); ++s) {
      RunConfig c;
      static_cast<RunSettings&>(c) = settings;
      c.source = RecordedSource{stream->stream.path};
      c.feed_mm_s = rs.feed_mm_s.value_or(files[0].segments[s].feed_mm_s.value_or(0.0));
      c.period_s = stream->stream.period_s;
      out.push_back({{0, s}, c, s, 0});
    }
    return out;
  }
  const std::size_t F = feeds_mm_s.size(), P = periods_s.size(), S = scalars.size();
  const std::size_t kinds = variants.size() * S + plugins.size() + (batched_lanes ? 1 : 0);
  // Unit of file f, kind k (variant x scalar, then each plug-in, then batched), feed i, period j.
  const auto unit = [&](std::size_t f, std::size_t kind, std::size_t i, std::size_t j) {
    return ((f * kinds + kind) * F + i) * P + j;
  };
  const auto add = [&](const RunPlace& place, RunSource source, std::size_t kind, std::size_t i, std::size_t j) {
    RunConfig c;
    static_cast<RunSettings&>(c) = settings;
    c.source = std::move(source);
    c.feed_mm_s = program_feed ? *curve(place).feed_mm_s : feeds_mm_s[i];
    c.period_s = periods_s[j];
    out.push_back({place, std::move(c), out.size(), unit(place.file, kind, i, j)});
  };
  for (std::size_t f = 0; f < files.size(); ++f)
    for (std::size_t s = 0; s < files[f].segments.size(); ++s) {
      for (std::size_t v = 0; v < variants.size(); ++v)
        for (std::size_t i = 0; i < F; ++i)
          for (std::size_t j = 0; j < P; ++j)
            for (std::size_t k = 0; k < S; ++k) add({f, s}, CoreSource{variants[v], scalars[k]}, v * S + k, i, j);
      for (std::size_t p = 0; p < plugins.size(); ++p)
        for (std::size_t i = 0; i < F; ++i)
          for (std::size_t j = 0; j < P; ++j) add({f, s}, PluginSource{plugins[p]}, variants.size() * S + p, i, j);
    }
  if (batched_lanes)
    for (std::size_t f = 0; f < files.size(); ++f)
      for (std::size_t s = 0; s < files[f].segments.size(); ++s)
        for (std::size_t i = 0; i < F; ++i)
          for (std::size_t j = 0; j < P; ++j) add({f, s}, BatchedSource{}, kinds - 1, i, j);
  return out;
}

RunPlan make_plan(const PlanRequest& request) {
  RunPlan plan;
  plan.variants = variants_of(request, plan.batched_lanes);
  plan.plugins = plugins_of(request);
  plan.feeds_mm_s = request.feeds_mm_s;
  plan.periods_s = request.periods_s;
  plan.scalars = request.scalars;
  plan.settings = request.settings;
  plan.isolate = request.isolate;
  plan.count_allocations = request.count_allocations;
  if (plan.batched_lanes)
    for (auto scalar : plan.scalars)
      if (scalar != CoreScalar::kDouble) throw PlanError("--variant batched runs in double only (--scalar double)");
  for (const auto& path : request.curve_files) {
    try {
      nurbs_io::Toolpath toolpath = nurbs_io::load_toolpath(path, request.format);
      plan.files.push_back({path, std::move(toolpath.segments)});
    } catch (const nurbs_io::CurveFileError& e) {
      throw PlanError(e.what());
    }
  }
  if (request.stream) plan_recorded(request, plan);
  if (!request.stream && plan.feeds_mm_s.empty()) use_program_feeds(plan);
  refuse_endless_runs(plan);
  return plan;
}

namespace {

/// The recorded plan's one measurement: every segment matched with its samples and measured;
/// the matched segments are the plan's runs, in program order.
PlanResults execute_recorded(const RunPlan& plan, unsigned threads) {
  const PlannedFile& program = plan.files[0];
  nurbs_io::Toolpath toolpath;
  toolpath.path = program.path;
  toolpath.segments = program.segments;
  PlanResults results;
  results.stream = verify_recorded(toolpath, plan.stream->stream, plan.stream->settings, threads);
  for (const auto& segment : results.stream->segments)
    results.runs.push_back({{0, segment.segment}, segment.run, segment.segment});
  return results;
}

}  // namespace

PlanResults execute(const RunPlan& plan, unsigned threads, const PlanProgress& progress,
                    const RunSelection& selection) {
  if (plan.stream) return execute_recorded(plan, threads);
  PlanResults results;
  std::vector<PlannedRun>& out = results.runs;
  const std::vector<RunSpec> runs = plan.runs();
  std::vector<const RunSpec*> lanes;
  std::optional<RunPlace> reference_place;  // the reference of the last segment measured
  std::optional<ReferenceCurve> reference;
  for (const RunSpec& spec : runs) {
    if (!selection.takes(spec)) continue;
    if (std::holds_alternative<BatchedSource>(spec.config.source)) {
      lanes.push_back(&spec);
      continue;
    }
    const nurbs_io::LoadedCurve& curve = plan.curve(spec.place);
    if (!reference_place || reference_place->file != spec.place.file ||
        reference_place->segment != spec.place.segment) {
      reference.emplace(make_reference(curve));
      reference_place = spec.place;
    }
    if (std::holds_alternative<PluginSource>(spec.config.source)) {
      out.push_back({spec.place, run_plugin_verified(plan, spec, *reference, threads), spec.index});
      continue;
    }
    Progress step_progress;
    if (progress) {
      const std::string label = run_label(spec.index + 1, runs.size(), curve.data.name, spec.config);
      step_progress = [&progress, label](std::size_t done, std::size_t n) { progress(label, done, n); };
    }
    try {
      out.push_back({spec.place, verify_run(curve, *reference, spec.config, threads, step_progress), spec.index});
    } catch (const std::invalid_argument& e) {  // e.g. a start feed the curve cannot keep
      throw PlanError(curve.path + ": --variant " + source_name(spec.config.source) + ": " + e.what());
    }
  }
  execute_batched(plan, lanes, threads, out);
  return results;
}

}  // namespace nurbs_verify
