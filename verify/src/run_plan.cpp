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

/// The selected lanes (segment x feed x period) as lanes of one batched interpolator; each lane
/// is then measured like any other run. Lanes are independent: a lane's periods are those of its
/// scalar twin whichever lanes run beside it.
void execute_batched(const RunPlan& plan, unsigned threads, const RunSelection& selection, std::size_t unit_base,
                     std::size_t index_base, std::vector<PlannedRun>& out) {
  std::vector<const nurbs_io::LoadedCurve*> lane_curves;
  std::vector<RunConfig> lane_configs;
  std::vector<RunPlace> lane_places;
  std::vector<std::size_t> lane_indices;
  std::size_t index = index_base;
  const std::size_t units_per_file = plan.feeds_mm_s.size() * plan.periods_s.size();
  for (std::size_t f = 0; f < plan.files.size(); ++f)
    for (std::size_t s = 0; s < plan.files[f].segments.size(); ++s)
      for (std::size_t i = 0; i < plan.feeds_mm_s.size(); ++i)
        for (std::size_t j = 0; j < plan.periods_s.size(); ++j, ++index) {
          const std::size_t unit = unit_base + f * plan.unit_kinds() * units_per_file + i * plan.periods_s.size() + j;
          if (!selection.takes(unit, index)) continue;
          RunConfig cfg;
          cfg.variant = nurbs::Variant::kChordLimited;
          cfg.batched = true;
          cfg.feed_mm_s = plan.feeds_mm_s[i];
          cfg.period_s = plan.periods_s[j];
          cfg.chord_tol_mm = plan.settings.chord_tol_mm;
          cfg.max_periods = plan.settings.max_periods;
          lane_places.push_back({f, s});
          lane_curves.push_back(&plan.curve(lane_places.back()));
          lane_configs.push_back(cfg);
          lane_indices.push_back(index);
        }
  if (lane_curves.empty()) return;
  auto lane_periods = run_batched(lane_curves, lane_configs);
  for (std::size_t i = 0; i < lane_curves.size(); ++i) {
    const auto reference = make_reference(lane_curves[i]->data);
    out.push_back({lane_places[i],
                   verify_periods(*lane_curves[i], reference, lane_configs[i], std::move(lane_periods[i]), threads),
                   lane_indices[i]});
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

std::size_t RunPlan::unit_kinds() const {
  return variants.size() * scalars.size() + plugins.size() + (batched ? 1 : 0);
}

std::size_t RunPlan::unit_count() const { return files.size() * unit_kinds() * feeds_mm_s.size() * periods_s.size(); }

std::vector<PlannedRun> execute(const RunPlan& plan, unsigned threads, const PlanProgress& progress,
                                const RunSelection& selection) {
  std::vector<PlannedRun> out;
  const std::size_t total = plan.run_count();
  const std::size_t F = plan.feeds_mm_s.size(), P = plan.periods_s.size(), S = plan.scalars.size();
  // Unit of file f, kind k (variant x scalar, then each plug-in, then batched), feed i, period j.
  auto unit = [&](std::size_t f, std::size_t kind, std::size_t i, std::size_t j) {
    return ((f * plan.unit_kinds() + kind) * F + i) * P + j;
  };
  std::size_t index = 0;
  for (std::size_t f = 0; f < plan.files.size(); ++f)
    for (std::size_t s = 0; s < plan.files[f].segments.size(); ++s) {
      const RunPlace place{f, s};
      const nurbs_io::LoadedCurve& curve = plan.curve(place);
      std::optional<ReferenceCurve> reference;  // built for the segment's first selected run
      for (std::size_t v = 0; v < plan.variants.size(); ++v)
        for (std::size_t i = 0; i < F; ++i)
          for (std::size_t j = 0; j < P; ++j)
            for (std::size_t k = 0; k < S; ++k, ++index) {
              if (!selection.takes(unit(f, v * S + k, i, j), index)) continue;
              if (!reference) reference.emplace(make_reference(curve.data));
              RunConfig cfg = plan.settings;
              cfg.variant = plan.variants[v];
              cfg.feed_mm_s = plan.feeds_mm_s[i];
              cfg.period_s = plan.periods_s[j];
              cfg.scalar = plan.scalars[k];
              Progress step_progress;
              if (progress) {
                const std::string label = run_label(index + 1, total, curve.data.name, cfg);
                step_progress = [&progress, label](std::size_t done, std::size_t n) { progress(label, done, n); };
              }
              try {
                out.push_back({place, verify_run(curve, *reference, cfg, threads, step_progress), index});
              } catch (const std::invalid_argument& e) {  // e.g. a start feed the curve cannot keep
                throw PlanError(curve.path + ": --variant " + nurbs::variant_name(cfg.variant) + ": " + e.what());
              }
            }
      for (std::size_t p = 0; p < plan.plugins.size(); ++p)
        for (std::size_t i = 0; i < F; ++i)
          for (std::size_t j = 0; j < P; ++j, ++index)
            if (selection.takes(unit(f, plan.variants.size() * S + p, i, j), index))
              out.push_back(
                  {place,
                   run_plugin_verified(plan, plan.plugins[p], place, plan.feeds_mm_s[i], plan.periods_s[j], threads),
                   index});
    }
  if (plan.batched) execute_batched(plan, threads, selection, unit(0, plan.unit_kinds() - 1, 0, 0), index, out);
  return out;
}

}  // namespace nurbs_verify
