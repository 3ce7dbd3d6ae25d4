#include "nurbs_verify/run_plan.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace nurbs_verify {
namespace {

/// The scalar variants a request names ("all" expands to kAllVariants); sets batched.
std::vector<nurbs::Variant> variants_of(const PlanRequest& request, bool& batched) {
  const bool has_tolerance = request.settings.chord_tol_mm.has_value();
  const bool has_limits = request.settings.max_accel_mm_s2 > 0 && request.settings.max_jerk_mm_s3 > 0;
  std::vector<nurbs::Variant> variants;
  for (const auto& name : request.variant_names) {
    if (parse_plugin_variant(name)) continue;  // loaded by make_plan
    if (name == "all") {
      variants.insert(variants.end(), nurbs::kAllVariants.begin(), nurbs::kAllVariants.end());
      continue;
    }
    if (name == "batched") {
      if (!has_tolerance) throw PlanError("--variant batched needs --chord-tol MM");
      batched = true;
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

std::string run_label(std::size_t index, std::size_t total, const std::string& curve, const RunConfig& c) {
  std::ostringstream os;
  os << "[" << index << "/" << total << "] " << curve << " " << run_variant_name(c) << " " << c.feed_mm_s << " mm/s";
  return os.str();
}

/// Every segment x feed x period as one lane of one batched interpolator; each lane is then
/// measured like any other run.
void execute_batched(const RunPlan& plan, unsigned threads, std::vector<PlannedRun>& out) {
  std::vector<const nurbs_io::LoadedCurve*> lane_curves;
  std::vector<RunConfig> lane_configs;
  std::vector<RunPlace> lane_places;
  for (std::size_t f = 0; f < plan.files.size(); ++f)
    for (std::size_t s = 0; s < plan.files[f].segments.size(); ++s)
      for (double feed : plan.feeds_mm_s)
        for (double period : plan.periods_s) {
          RunConfig cfg;
          cfg.variant = nurbs::Variant::kChordLimited;
          cfg.batched = true;
          cfg.feed_mm_s = feed;
          cfg.period_s = period;
          cfg.chord_tol_mm = plan.settings.chord_tol_mm;
          cfg.max_periods = plan.settings.max_periods;
          lane_places.push_back({f, s});
          lane_curves.push_back(&plan.curve(lane_places.back()));
          lane_configs.push_back(cfg);
        }
  auto lane_periods = run_batched(lane_curves, lane_configs);
  for (std::size_t i = 0; i < lane_curves.size(); ++i) {
    const auto reference = make_reference(lane_curves[i]->data);
    out.push_back({lane_places[i],
                   verify_periods(*lane_curves[i], reference, lane_configs[i], std::move(lane_periods[i]), threads)});
  }
}

/// A plug-in's run, checked period by period as it ran (plugin.hpp), then measured; its fault,
/// if any, fails the run with the periods up to it measured.
VerifiedRun run_plugin_verified(const RunPlan& plan, const std::shared_ptr<const Plugin>& plugin, const RunPlace& place,
                                double feed, double period, unsigned threads) {
  const nurbs_io::LoadedCurve& curve = plan.curve(place);
  RunConfig cfg = plan.settings;
  cfg.plugin = plugin;
  cfg.feed_mm_s = feed;
  cfg.period_s = period;
  PluginRun run;
  try {
    run = run_plugin(*plugin, curve, cfg, plan.isolate);
  } catch (const PluginError& e) {
    throw PlanError(curve.path + ": " + e.what());
  }
  VerifiedRun verified = verify_periods(curve, make_reference(curve.data), cfg, std::move(run.periods), threads);
  if (run.fault) verified.period_faults.push_back(plugin->name() + ": " + *run.fault);
  return verified;
}

/// Length of the control polygon, mm: what a run's estimate of its periods starts from.
double polygon_length(const nurbs_io::CurveData& d) {
  double l = 0;
  for (std::size_t i = 1; i < d.control_points.size(); ++i)
    l += nurbs::norm(d.control_points[i] - d.control_points[i - 1]);
  return l;
}

/// Refuses, before the first period, a run whose estimate L / (V T) (L the control polygon's
/// length) is over its limit of periods: it could not end within it.
void refuse_endless_runs(const RunPlan& plan) {
  for (const auto& file : plan.files)
    for (const auto& segment : file.segments) {
      const double length = polygon_length(segment.data);
      if (!std::isfinite(length))
        throw PlanError(file.path + ": " + segment.data.name +
                        ": the control polygon's length overflows a double (coordinates too large for a run)");
      for (double feed : plan.feeds_mm_s)
        for (double period : plan.periods_s) {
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
        }
    }
}

}  // namespace

std::size_t RunPlan::curve_count() const {
  std::size_t n = 0;
  for (const auto& f : files) n += f.segments.size();
  return n;
}

std::size_t RunPlan::run_count() const {
  return curve_count() * (variants.size() * scalars.size() + (batched ? 1 : 0) + plugins.size()) * feeds_mm_s.size() *
         periods_s.size();
}

RunPlan make_plan(const PlanRequest& request) {
  RunPlan plan;
  plan.variants = variants_of(request, plan.batched);
  plan.feeds_mm_s = request.feeds_mm_s;
  plan.periods_s = request.periods_s;
  plan.scalars = request.scalars;
  plan.settings = request.settings;
  plan.isolate = request.isolate;
  for (const auto& name : request.variant_names)
    if (const auto spec = parse_plugin_variant(name)) {
      try {
        plan.plugins.push_back(std::make_shared<const Plugin>(spec->first, spec->second));
      } catch (const PluginError& e) {
        throw PlanError(std::string("--variant ") + name + ": " + e.what());
      }
    }
  if (plan.batched)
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
  refuse_endless_runs(plan);
  return plan;
}

std::vector<PlannedRun> execute(const RunPlan& plan, unsigned threads, const PlanProgress& progress) {
  std::vector<PlannedRun> out;
  const std::size_t total = plan.run_count();
  for (std::size_t f = 0; f < plan.files.size(); ++f)
    for (std::size_t s = 0; s < plan.files[f].segments.size(); ++s) {
      const RunPlace place{f, s};
      const nurbs_io::LoadedCurve& curve = plan.curve(place);
      const ReferenceCurve reference = make_reference(curve.data);
      for (auto variant : plan.variants)
        for (double feed : plan.feeds_mm_s)
          for (double period : plan.periods_s)
            for (auto scalar : plan.scalars) {
              RunConfig cfg = plan.settings;
              cfg.variant = variant;
              cfg.feed_mm_s = feed;
              cfg.period_s = period;
              cfg.scalar = scalar;
              Progress step_progress;
              if (progress) {
                const std::string label = run_label(out.size() + 1, total, curve.data.name, cfg);
                step_progress = [&progress, label](std::size_t done, std::size_t n) { progress(label, done, n); };
              }
              try {
                out.push_back({place, verify_run(curve, reference, cfg, threads, step_progress)});
              } catch (const std::invalid_argument& e) {  // e.g. a start feed the curve cannot keep
                throw PlanError(curve.path + ": --variant " + nurbs::variant_name(variant) + ": " + e.what());
              }
            }
      for (const auto& plugin : plan.plugins)
        for (double feed : plan.feeds_mm_s)
          for (double period : plan.periods_s)
            out.push_back({place, run_plugin_verified(plan, plugin, place, feed, period, threads)});
    }
  if (plan.batched) execute_batched(plan, threads, out);
  return out;
}

}  // namespace nurbs_verify
