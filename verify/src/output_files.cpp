#include "nurbs_verify/output_files.hpp"

#include <map>
#include <set>
#include <sstream>

namespace nurbs_verify {
namespace {

/// "part.csv" + "-x" -> "part-x.csv"; a base without an extension gets the suffix at its end.
std::string with_suffix(const std::string& base, const std::string& suffix) {
  const auto dot = base.rfind('.');
  const bool has_ext = dot != std::string::npos && base.find('/', dot) == std::string::npos;
  return has_ext ? base.substr(0, dot) + suffix + base.substr(dot) : base + suffix;
}

/// Hands out each key once: a repeat gets -2, -3, ... (skipping keys already taken).
class UniqueKeys {
 public:
  std::string take(const std::string& name) {
    const std::string key = file_name_part(name);
    std::string candidate = key;
    for (int n = 2; !taken_.insert(candidate).second; ++n) candidate = key + "-" + std::to_string(n);
    return candidate;
  }

 private:
  std::set<std::string> taken_;
};

}  // namespace

std::string file_name_part(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '_';
  if (out.empty() || out == "." || out == "..") out = "_";
  return out;
}

OutputNames::OutputNames(const RunPlan& plan, std::string trace_base, std::string geometry_base)
    : plan_(&plan), trace_base_(std::move(trace_base)), geometry_base_(std::move(geometry_base)) {
  UniqueKeys trace_keys, curve_keys;
  for (const auto& file : plan.files) {
    const bool several = file.segments.size() > 1;
    file_keys_.push_back(several ? trace_keys.take(nurbs_io::path_stem(file.path)) : std::string());
    curve_keys_.emplace_back();
    for (const auto& segment : file.segments) {
      const std::string key = curve_keys.take(segment.data.name);
      curve_keys_.back().push_back(key);
      if (!several) file_keys_.back() = trace_keys.take(segment.data.name);
    }
  }
  if (trace_base_.empty()) return;
  // One trace a run unit (a file's runs of one source, feed and period: a toolpath's segments
  // share it), each name handed out once: "--feed 100,100", or curve "p" under plug-in
  // "c-taylor2" beside curve "p-c" under "taylor2", would otherwise write one file twice.
  const std::vector<RunSpec> runs = plan.runs();
  std::map<std::size_t, std::string> unit_names;
  for (const RunSpec& r : runs) unit_names.try_emplace(r.unit);
  UniqueKeys trace_files;
  for (const RunSpec& r : runs) {
    std::string& name = unit_names[r.unit];
    if (name.empty()) {
      const RunConfig& c = r.config;
      std::ostringstream suffix;
      suffix << file_keys_[r.place.file] << "-" << file_name_part(source_name(c.source)) << "-f" << c.feed_mm_s << "-T"
             << c.period_s << "-" << scalar_name(source_scalar(c.source));
      // A stream has one per-sample trace, whatever its segments; one unit has the base itself.
      name = plan.stream || unit_names.size() == 1 ? trace_base_
                                                   : with_suffix(trace_base_, "-" + trace_files.take(suffix.str()));
    }
    trace_by_run_[r.index] = name;
  }
}

std::string OutputNames::trace(const PlannedRun& run) const {
  const auto it = trace_by_run_.find(run.index);
  return it == trace_by_run_.end() ? std::string() : it->second;
}

std::string OutputNames::geometry(const RunPlace& place) const {
  if (geometry_base_.empty()) return "";
  if (plan_->curve_count() == 1) return geometry_base_;
  return with_suffix(geometry_base_, "-" + curve_keys_[place.file][place.segment]);
}

std::vector<std::pair<std::string, std::string>> OutputNames::all_files() const {
  std::vector<std::pair<std::string, std::string>> out;
  std::set<std::string> seen;
  const auto add = [&](const char* option, const std::string& name) {
    if (!name.empty() && seen.insert(name).second) out.emplace_back(option, name);
  };
  for (const auto& [index, name] : trace_by_run_) add("--trace", name);
  for (std::size_t f = 0; f < plan_->files.size(); ++f)
    for (std::size_t s = 0; s < plan_->files[f].segments.size(); ++s) add("--geometry", geometry({f, s}));
  return out;
}

}  // namespace nurbs_verify
