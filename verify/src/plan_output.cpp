#include "nurbs_verify/plan_output.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <string_view>
#include <tuple>

#include "nurbs_verify/run_output.hpp"

namespace nurbs_verify {
namespace {

using nlohmann::json;

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

/// A run's metrics and, so nurbs-report finds them from the JSON alone, its files.
json run_json(const RunPlan& plan, const PlannedRun& r, const OutputNames& names) {
  json j = run_to_json(r.run);
  j["run_index"] = r.index;
  const PlannedFile& file = plan.files[r.place.file];
  if (file.segments.size() > 1) {
    j["toolpath_file"] = file.path;
    j["segment"] = r.place.segment + 1;
    j["segments"] = file.segments.size();
  }
  if (const std::string trace = names.trace(r); !trace.empty()) j["trace_file"] = trace;
  if (const std::string geometry = names.geometry(r.place); !geometry.empty()) j["geometry_file"] = geometry;
  return j;
}

/// Totals over the segments of one toolpath file under one configuration.
struct PathTotals {
  json doc;
  double chord_sq_sum = 0;  ///< sum of steps x rms^2

  PathTotals(const PlannedFile& file, const RunConfig& c, const RunMetrics& m, bool program_feed) {
    doc = {{"toolpath_file", file.path},
           {"variant", source_name(c.source)},
           {"scalar", scalar_name(source_scalar(c.source))},
           {"feed_mm_s", program_feed ? json(nullptr) : json(c.feed_mm_s)},
           {"feed_from_program", program_feed},
           {"period_s", c.period_s},
           {"chord_tol_mm", optional_json(c.chord_tol_mm)},
           {"segments", 0},
           {"steps", 0},
           {"duration_s", 0.0},
           {"arc_length_mm", 0.0},
           {"chord_error_max_mm", 0.0},
           {"feed_fluctuation_max", 0.0},
           {"steps_over_tol", m.steps_over_tol ? json(0) : json(nullptr)},
           {"steps_undecided", m.steps_undecided ? json(0) : json(nullptr)}};
  }

  void add(const RunMetrics& m) {
    doc["segments"] = doc["segments"].get<std::size_t>() + 1;
    doc["steps"] = doc["steps"].get<std::size_t>() + m.steps;
    doc["duration_s"] = doc["duration_s"].get<double>() + m.duration_s;
    doc["arc_length_mm"] = doc["arc_length_mm"].get<double>() + m.arc_length_mm;
    doc["chord_error_max_mm"] = std::max(doc["chord_error_max_mm"].get<double>(), m.chord_error_max_mm);
    doc["feed_fluctuation_max"] = std::max(doc["feed_fluctuation_max"].get<double>(), m.feed_fluctuation_max);
    if (m.steps_over_tol) doc["steps_over_tol"] = doc["steps_over_tol"].get<std::size_t>() + *m.steps_over_tol;
    if (m.steps_undecided) doc["steps_undecided"] = doc["steps_undecided"].get<std::size_t>() + *m.steps_undecided;
    chord_sq_sum += static_cast<double>(m.steps) * m.chord_error_rms_mm * m.chord_error_rms_mm;
    doc["chord_error_rms_mm"] = std::sqrt(chord_sq_sum / doc["steps"].get<double>());
  }
};

/// The totals of every toolpath of several segments, in file order.
json path_totals(const RunPlan& plan, const std::vector<PlannedRun>& runs, const OutputNames& names) {
  using Key = std::tuple<std::size_t, std::string, double, double, int>;
  std::map<Key, std::size_t> index;
  std::vector<PathTotals> totals;
  for (const auto& r : runs) {
    const PlannedFile& file = plan.files[r.place.file];
    if (file.segments.size() < 2) continue;
    const RunConfig& c = r.run.config;
    const Key key{r.place.file, source_name(c.source), plan.program_feed ? 0.0 : c.feed_mm_s, c.period_s,
                  static_cast<int>(source_scalar(c.source))};
    auto [it, fresh] = index.try_emplace(key, totals.size());
    if (fresh) {
      totals.emplace_back(file, c, r.run.metrics, plan.program_feed);
      totals.back().doc["first_run_index"] = r.index;  // its place in the plan, for nurbs-merge
    }
    totals[it->second].add(r.run.metrics);
    if (const std::string trace = names.trace(r); !trace.empty()) totals[it->second].doc["trace_file"] = trace;
  }
  json out = json::array();
  for (auto& t : totals) out.push_back(std::move(t.doc));
  return out;
}

}  // namespace

void write_results_json(const std::string& path, const RunPlan& plan, const std::vector<PlannedRun>& runs,
                        const OutputNames& names, json rest, const RunJsonHook& hook) {
  json doc = std::move(rest);
  if (json paths = path_totals(plan, runs, names); !paths.empty()) doc["paths"] = std::move(paths);
  doc["context"] = run_context();
  // The document around its runs, dumped with a marker where they go; each run dumped alone.
  const std::string marker = "nurbs-verify: the runs go here";
  doc["runs"] = marker;
  const std::string text = doc.dump(1, ' ', false, json::error_handler_t::replace);
  const std::string quoted = "\"runs\": \"" + marker + "\"";
  const std::size_t at = text.find(quoted);
  nurbs_io::OutputFile out(path, "--json");
  std::ostream& s = out.stream();
  s.write(text.data(), static_cast<std::streamsize>(at + quoted.size() - marker.size() - 2));
  s << (runs.empty() ? "[]" : "[\n");
  std::string run_text;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    json j = run_json(plan, runs[i], names);
    if (hook) hook(i, j);
    run_text = j.dump(1, ' ', false, json::error_handler_t::replace);
    s << "  ";
    for (const char c : run_text) (c == '\n') ? s << "\n  " : s << c;  // two levels in: "runs", its array
    s << (i + 1 < runs.size() ? ",\n" : "\n ]");
  }
  s << std::string_view(text).substr(at + quoted.size()) << "\n";
  out.commit();
}

void refuse_colliding_outputs(const RunPlan& plan, const OutputNames& names, const std::string& json_out,
                              const std::string& markdown_out) {
  std::vector<std::pair<std::string, std::string>> outputs;
  if (!json_out.empty()) outputs.emplace_back("--json", json_out);
  if (!markdown_out.empty()) outputs.emplace_back("--markdown", markdown_out);
  for (auto& file : names.all_files()) outputs.push_back(std::move(file));
  std::vector<std::string> inputs;
  for (const auto& file : plan.files) inputs.push_back(file.path);
  if (plan.stream) inputs.push_back(plan.stream->stream.path);
  for (const auto& plugin : plan.plugins) inputs.push_back(plugin->path());
  nurbs_io::refuse_collisions(outputs, inputs);
}

std::vector<std::string> write_traces(const std::vector<PlannedRun>& runs, const OutputNames& names) {
  std::map<std::string, std::unique_ptr<nurbs_io::OutputFile>> open;
  std::vector<std::string> written;
  for (const auto& r : runs) {
    const std::string path = names.trace(r);
    auto [it, fresh] = open.try_emplace(path);
    if (fresh) it->second = std::make_unique<nurbs_io::OutputFile>(path, "--trace"), written.push_back(path);
    write_trace(it->second->stream(), r.run, r.place.segment + 1, fresh);
  }
  for (auto& [path, file] : open) file->commit();
  return written;
}

void write_geometries(const RunPlan& plan, const OutputNames& names, int samples) {
  for (std::size_t f = 0; f < plan.files.size(); ++f)
    for (std::size_t s = 0; s < plan.files[f].segments.size(); ++s) {
      nurbs_io::OutputFile out(names.geometry({f, s}), "--geometry");
      write_geometry(out.stream(), make_reference(plan.files[f].segments[s]), samples);
      out.commit();
    }
}

void write_text(const std::string& path, const std::string& text, const char* option) {
  nurbs_io::write_file(path, text, option);
}

}  // namespace nurbs_verify
