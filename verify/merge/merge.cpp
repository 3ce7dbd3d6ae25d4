#include "merge.hpp"

#include <algorithm>
#include <map>
#include <sstream>

#include "nurbs_io/bounded_json.hpp"
#include "nurbs_io/curve_file.hpp"
#include "nurbs_io/read_file.hpp"

namespace nurbs_merge {
namespace {

using nlohmann::json;
using nurbs_verify::SweepError;

struct ShardFile {
  std::string path;
  json doc;
  std::size_t index = 0, count = 0;
};

/// At most `most` numbers of a list, then "and N more".
std::string listed(const std::vector<std::size_t>& numbers, std::size_t most = 10) {
  std::ostringstream os;
  for (std::size_t i = 0; i < numbers.size() && i < most; ++i) os << (i ? ", " : "") << numbers[i];
  if (numbers.size() > most) os << " and " << numbers.size() - most << " more";
  return os.str();
}

ShardFile read_shard(const std::string& path, std::size_t& bytes_read) {
  ShardFile f{path, {}};
  try {  // a regular file under the size limit (a FIFO or a folder is named, never read), nested as results are
    const std::string text = nurbs_io::read_file_limited(path, kMaxShardBytes, "the shard result");
    bytes_read += text.size();
    if (bytes_read > kMaxSweepBytes)
      throw SweepError(path + ": the shards given so far hold " + std::to_string(bytes_read) +
                       " bytes, over the limit of " + std::to_string(kMaxSweepBytes) + " a merge reads");
    f.doc = nurbs_io::parse_bounded_json(text, path);
  } catch (const nurbs_io::CurveFileError& e) {
    throw SweepError(e.what());
  }
  const json* s = f.doc.is_object() && f.doc.contains("shard") ? &f.doc["shard"] : nullptr;
  if (!s || !s->is_object())
    throw SweepError(path + ": no \"shard\" record (not a result of nurbs-stress or nurbs-verify --json)");
  for (const char* key : {"tool", "command", "commit"})
    if (!s->contains(key) || !(*s)[key].is_string()) throw SweepError(path + ": shard record without \"" + key + "\"");
  for (const char* key : {"index", "count"})
    if (!s->contains(key) || !(*s)[key].is_number_unsigned())
      throw SweepError(path + ": shard record without a whole \"" + key + "\"");
  f.index = (*s)["index"];
  f.count = (*s)["count"];
  if (f.count == 0 || f.index >= f.count)
    throw SweepError(path + ": shard " + std::to_string(f.index) + "/" + std::to_string(f.count) + " is no shard");
  return f;
}

/// The shards in index order, checked to be the N shards of one sweep.
std::vector<ShardFile> one_sweep(const std::vector<std::string>& paths) {
  if (paths.empty()) throw SweepError("no shard result given");
  std::vector<ShardFile> files;
  std::size_t bytes = 0;
  for (const auto& p : paths) files.push_back(read_shard(p, bytes));
  const ShardFile& first = files.front();
  for (const auto& f : files)
    for (const char* key : {"tool", "commit", "command", "count"})
      if (f.doc["shard"][key] != first.doc["shard"][key])
        throw SweepError(f.path + ": a shard of another sweep: " + key + " " + f.doc["shard"][key].dump() + ", " +
                         first.path + " has " + first.doc["shard"][key].dump());
  // By the files given, not by the count they claim: a count of 1e9 is no table of 1e9 entries.
  std::map<std::size_t, const ShardFile*> by_index;
  for (const auto& f : files) {
    const auto [at, fresh] = by_index.emplace(f.index, &f);
    if (!fresh)
      throw SweepError("shard " + std::to_string(f.index) + "/" + std::to_string(f.count) +
                       " given twice: " + at->second->path + " and " + f.path);
  }
  if (by_index.size() != first.count) {
    std::vector<std::size_t> missing;  // the first ten
    for (std::size_t k = 0; k < first.count && missing.size() < 10; ++k)
      if (!by_index.count(k)) missing.push_back(k);
    const std::size_t absent = first.count - by_index.size();
    std::string list = listed(missing);
    if (absent > missing.size()) list += " and " + std::to_string(absent - missing.size()) + " more";
    throw SweepError(std::string(absent == 1 ? "shard " : "shards ") + list + " of " + std::to_string(first.count) +
                     " missing (no result file among the " + std::to_string(files.size()) +
                     " given: a shard that failed to finish writes none)");
  }
  std::sort(files.begin(), files.end(), [](const ShardFile& a, const ShardFile& b) { return a.index < b.index; });
  return files;
}

/// The merged shard record: the sweep's, with times summed (and the longest shard's wall time).
json merged_record(const std::vector<ShardFile>& files) {
  json r = files.front().doc["shard"];
  double wall = 0, cpu = 0, longest = 0;
  for (const auto& f : files) {
    const double w = f.doc["shard"].value("wall_s", 0.0);
    wall += w;
    longest = std::max(longest, w);
    cpu += f.doc["shard"].value("cpu_s", 0.0);
  }
  r["index"] = 0;
  r["count"] = 1;
  r["merged_shards"] = files.size();
  r["wall_s"] = wall;
  r["longest_shard_wall_s"] = longest;
  r["cpu_s"] = cpu;
  return r;
}

/// The larger of two worst figures, ties to the lower case then variant (stress.hpp's Worst).
void fold_worst(json& into, const json& w) {
  if (w.is_null()) return;
  if (into.is_null()) {
    into = w;
    return;
  }
  const double a = into["value"], b = w["value"];
  const std::uint64_t ca = into["case"], cb = w["case"];
  const std::string va = into["variant"], vb = w["variant"];
  if (b > a || (b == a && (cb < ca || (cb == ca && vb < va)))) into = w;
}

/// A plug-in's step() allocations of two shards as one (stress.hpp's StepAllocations).
void fold_allocations(json& into, const json& shard) {
  for (const auto& [name, a] : shard.items()) {
    json& m = into[name];
    if (m.is_null()) {
      m = a;
      continue;
    }
    for (const char* count : {"runs", "runs_allocating", "allocations", "periods"})
      m[count] = m[count].get<std::uint64_t>() + a[count].get<std::uint64_t>();
    fold_worst(m["per_period_max"], a["per_period_max"]);
  }
}

/// A whole number of a stress shard, named by its field when it is not one.
std::uint64_t whole(const ShardFile& f, const json& v, const std::string& field) {
  if (!v.is_number_unsigned()) throw SweepError(f.path + ": \"" + field + "\" " + v.dump() + " is no whole number");
  return v.get<std::uint64_t>();
}

/// A stress shard's counts against what it holds: failed cases at most its cases, the failures
/// listed as many as nurbs-stress lists (the kMaxListedFailures lowest), each inside its block.
void check_stress_counts(const ShardFile& f, std::uint64_t block_first, std::uint64_t block_count) {
  const std::uint64_t failed = whole(f, f.doc.value("failed_cases", json()), "failed_cases");
  if (failed > block_count)
    throw SweepError(f.path + ": \"failed_cases\" " + std::to_string(failed) + " is more than its " +
                     std::to_string(block_count) + " cases");
  const json& listed_failures = f.doc.value("failures", json());
  if (!listed_failures.is_array()) throw SweepError(f.path + ": \"failures\" is no list");
  const std::uint64_t expected = std::min<std::uint64_t>(failed, nurbs_verify::kMaxListedFailures);
  if (listed_failures.size() != expected)
    throw SweepError(f.path + ": " + std::to_string(listed_failures.size()) + " failures listed for \"failed_cases\" " +
                     std::to_string(failed) + " (nurbs-stress lists " + std::to_string(expected) + ")");
  for (std::size_t i = 0; i < listed_failures.size(); ++i) {
    const json& x = listed_failures[i];
    const std::uint64_t c =
        whole(f, x.is_object() ? x.value("case", json()) : json(), "failures[" + std::to_string(i) + "].case");
    if (c < block_first || c - block_first >= block_count)
      throw SweepError(f.path + ": failures[" + std::to_string(i) + "] is case " + std::to_string(c) +
                       ", outside its cases " + std::to_string(block_first) + ".." +
                       std::to_string(block_first + block_count - 1));
  }
  const json& figures = f.doc.value("figures", json());
  if (!figures.is_object()) throw SweepError(f.path + ": no \"figures\" record");
  whole(f, figures.value("runs", json()), "figures.runs");
  whole(f, figures.value("periods", json()), "figures.periods");
}

Merged merge_stress(const std::vector<ShardFile>& files) {
  const json& first = files.front().doc;
  const std::uint64_t sweep_first = first["sweep"]["first"], sweep_count = first["sweep"]["count"];
  json failures = json::array(), worst_arc, worst_stall, allocations = json::object();
  std::uint64_t runs = 0, periods = 0, failed = 0, printed = 0;
  for (const auto& f : files) {
    const auto [block_first, block_count] = nurbs_verify::shard_block({f.index, f.count}, sweep_first, sweep_count);
    if (f.doc["cases"]["first"] != block_first || f.doc["cases"]["count"] != block_count)
      throw SweepError(f.path + ": covers cases from " + f.doc["cases"]["first"].dump() + " (" +
                       f.doc["cases"]["count"].dump() + " cases); shard " + std::to_string(f.index) +
                       " of the sweep is " + std::to_string(block_count) + " cases from " +
                       std::to_string(block_first));
    check_stress_counts(f, block_first, block_count);
    failed += f.doc["failed_cases"].get<std::uint64_t>();
    if (f.doc.contains("plugin_printed_lines")) printed += f.doc["plugin_printed_lines"].get<std::uint64_t>();
    for (const auto& x : f.doc["failures"])
      if (failures.size() < nurbs_verify::kMaxListedFailures) failures.push_back(x);  // the lowest cases
    runs += f.doc["figures"]["runs"].get<std::uint64_t>();
    periods += f.doc["figures"]["periods"].get<std::uint64_t>();
    fold_worst(worst_arc, f.doc["figures"]["arc_per_feed_period"]);
    fold_worst(worst_stall, f.doc["figures"]["periods_per_stall_bound"]);
    if (f.doc["figures"].contains("plugin_allocations"))
      fold_allocations(allocations, f.doc["figures"]["plugin_allocations"]);
  }
  Merged m;
  m.doc = first;
  m.doc["shard"] = merged_record(files);
  m.doc["cases"] = first["sweep"];
  m.doc["failed_cases"] = failed;
  m.doc["plugin_printed_lines"] = printed;
  m.doc["failures"] = failures;  // shards are disjoint blocks in case order: the lowest listed
  m.doc["figures"] = {{"runs", runs},
                      {"periods", periods},
                      {"arc_per_feed_period", worst_arc},
                      {"periods_per_stall_bound", worst_stall},
                      {"plugin_allocations", allocations}};
  m.failures = failed;
  std::ostringstream os;
  os << "nurbs-merge: " << files.size() << " shards of '" << first["shard"]["command"].get<std::string>()
     << "': " << sweep_count << " cases, " << m.failures << " failed, " << runs << " runs, " << periods << " periods";
  if (!worst_arc.is_null())
    os << "; worst arc " << worst_arc["value"].get<double>() << " V T (case " << worst_arc["case"] << ", "
       << worst_arc["variant"].get<std::string>() << ")";
  os << "; CPU " << m.doc["shard"]["cpu_s"].get<double>() << " s";
  m.summary = os.str();
  return m;
}

/// A verify result's runs (one shape: {"runs": [...]}, docs/nurbs-verify.md).
std::vector<json> runs_of(const ShardFile& f) {
  if (f.doc.contains("recorded"))
    throw SweepError(f.path + ": a recorded stream's result (nurbs-verify --recorded) is measured whole, no shard");
  if (!f.doc.contains("runs") || !f.doc["runs"].is_array()) throw SweepError(f.path + ": no \"runs\" list");
  return f.doc["runs"].get<std::vector<json>>();
}

/// A verify shard's failure: of a run that shard holds (its run_index, a whole number).
void check_verify_failure(const ShardFile& f, const json& x,
                          const std::map<std::size_t, std::pair<json, std::string>>& runs) {
  const json& i = x.is_object() ? x.value("run_index", json()) : json();
  if (!i.is_number_unsigned())
    throw SweepError(f.path + ": a failure without a whole run_index: " + x.dump().substr(0, 80));
  const auto at = runs.find(i.get<std::size_t>());
  if (at == runs.end() || at->second.second != f.path)
    throw SweepError(f.path + ": a failure of run " + i.dump() + ", which is not among its runs");
}

Merged merge_verify(const std::vector<ShardFile>& files) {
  const ShardFile& head = files.front();
  const json& first = head.doc;
  const std::size_t total = first.value("runs_total", std::size_t{0});
  std::map<std::size_t, std::pair<json, std::string>> runs;  // by run_index, with its file
  std::vector<json> paths, failures;
  for (const auto& f : files) {
    if (f.doc.value("runs_total", std::size_t{0}) != total)
      throw SweepError(f.path + ": a plan of " + f.doc.value("runs_total", json()).dump() + " runs, " + head.path +
                       "'s has " + std::to_string(total));
    for (auto& run : runs_of(f)) {
      if (!run.contains("run_index") || !run["run_index"].is_number_unsigned())
        throw SweepError(f.path + ": a run without a run_index");
      const std::size_t i = run["run_index"];
      if (i >= total)
        throw SweepError(f.path + ": run_index " + std::to_string(i) + " of a plan of " + std::to_string(total));
      if (runs.count(i))
        throw SweepError("run " + std::to_string(i) + " is in two shards: " + runs[i].second + " and " + f.path);
      runs[i] = {std::move(run), f.path};
    }
    if (f.doc.contains("paths"))
      for (const auto& p : f.doc["paths"]) paths.push_back(p);
    if (f.doc.contains("failures"))
      for (const auto& x : f.doc["failures"]) {
        check_verify_failure(f, x, runs);
        failures.push_back(x);
      }
  }
  if (runs.size() != total) {          // by the runs given, not the total claimed: 1e12 is no loop of 1e12
    std::vector<std::size_t> missing;  // the first ten
    for (std::size_t i = 0; missing.size() < 10 && i < total; ++i)
      if (!runs.count(i)) missing.push_back(i);
    std::string list = listed(missing);
    if (total - runs.size() > missing.size())
      list += " and " + std::to_string(total - runs.size() - missing.size()) + " more";
    throw SweepError("runs " + list + " of " + std::to_string(total) + " are in no shard");
  }
  auto by_run = [](const char* key) {
    return [key](const json& a, const json& b) { return a[key].get<std::size_t>() < b[key].get<std::size_t>(); };
  };
  std::stable_sort(paths.begin(), paths.end(), by_run("first_run_index"));
  std::stable_sort(failures.begin(), failures.end(), by_run("run_index"));
  Merged m;
  m.doc["runs"] = json::array();
  for (auto& [i, run] : runs) m.doc["runs"].push_back(std::move(run.first));
  if (!paths.empty()) m.doc["paths"] = paths;
  m.doc["context"] = first["context"];
  m.doc["failures"] = failures;
  m.doc["shard"] = merged_record(files);
  m.doc["runs_total"] = total;
  m.failures = failures.size();
  std::ostringstream os;
  os << "nurbs-merge: " << files.size() << " shards of '" << first["shard"]["command"].get<std::string>()
     << "': " << total << " runs, " << m.failures << " gate failures; CPU " << m.doc["shard"]["cpu_s"].get<double>()
     << " s";
  m.summary = os.str();
  return m;
}

}  // namespace

Merged merge_shards(const std::vector<std::string>& paths) {
  const std::vector<ShardFile> files = one_sweep(paths);
  const std::string tool = files.front().doc["shard"]["tool"];
  try {
    if (tool == "nurbs-stress") return merge_stress(files);
    if (tool == "nurbs-verify") return merge_verify(files);
  } catch (const json::exception& e) {  // a field of the wrong type or missing
    throw SweepError("a shard result of " + tool + " lacks what its tool writes: " + e.what());
  }
  throw SweepError(files.front().path + ": tool '" + tool + "' (nurbs-stress or nurbs-verify)");
}

}  // namespace nurbs_merge
