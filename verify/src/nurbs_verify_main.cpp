// nurbs-verify: runs core interpolators on curve files and measures every period against
// the independent 50-digit reference. Exit codes: 0 pass, 1 a gate (--max-*) failed or a
// run did not finish, 2 bad input.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "nurbs/batched.hpp"
#include "nurbs_io/toolpath.hpp"
#include "nurbs_verify/measurement.hpp"
#include "nurbs_verify/run_output.hpp"

namespace {

constexpr int kExitGateFailed = 1;
constexpr int kExitBadInput = 2;

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void require_positive(const std::vector<double>& values, const char* option, const char* unit) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]) || !(values[i] > 0)) {
      std::ostringstream os;
      os << option << ": value " << values[i] << (values.size() > 1 ? " (item " + std::to_string(i) + ")" : "")
         << " must be a finite number > 0 (" << unit << ")";
      throw BadInput(os.str());
    }
}

std::string trace_path(const std::string& base, const nurbs_verify::VerifiedRun& r, bool several) {
  if (!several) return base;
  const auto dot = base.rfind('.');
  const bool has_ext = dot != std::string::npos && base.find('/', dot) == std::string::npos;
  std::ostringstream suffix;
  suffix << "-" << r.curve_name << "-" << nurbs_verify::run_variant_name(r.config) << "-f" << r.config.feed_mm_s
         << "-T" << r.config.period_s << "-" << nurbs_verify::scalar_name(r.config.scalar);
  return has_ext ? base.substr(0, dot) + suffix.str() + base.substr(dot) : base + suffix.str();
}

/// Where a curve came from: its toolpath file and its place in it (from 1).
struct SegmentOf {
  std::string file;
  std::size_t index = 1, count = 1;
};

/// A trace or JSON key for the runs of one path file under one configuration.
std::string path_key(const std::string& file, const nurbs_verify::RunConfig& c) {
  std::ostringstream os;
  os << file << "|" << nurbs_verify::run_variant_name(c) << "|" << c.feed_mm_s << "|" << c.period_s << "|"
     << nurbs_verify::scalar_name(c.scalar);
  return os.str();
}

std::string geometry_path(const std::string& base, const std::string& curve, bool several) {
  if (!several) return base;
  const auto dot = base.rfind('.');
  const bool has_ext = dot != std::string::npos && base.find('/', dot) == std::string::npos;
  return has_ext ? base.substr(0, dot) + "-" + curve + base.substr(dot) : base + "-" + curve;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "nurbs-verify: run NURBS interpolators period by period and measure every step against an independent\n"
      "50-digit reference (true arc length, exact chord error, evaluation error).\n"
      "Lists take commas or repeats (--feed 30,60,100); every combination of curve x variant x feed x period x\n"
      "scalar is one run. Exit codes: 0 pass, 1 a --max-* gate failed or a run did not finish, 2 bad input."};
  app.get_formatter()->column_width(34);
  std::vector<std::string> curve_files, variant_names;
  std::vector<double> feeds, periods;
  std::vector<std::string> scalars{"double"};
  double chord_tol = 0, max_chord = 0, max_fluct = 0;
  std::string json_out, trace_out, markdown_out, geometry_out;
  unsigned threads = 0;
  int geometry_samples = 4000;
  bool quiet = false;

  std::string format_name;
  app.add_option("--curve", curve_files,
                 "Curve or toolpath file(s): curve JSON (data/README.md), G-code with NURBS blocks (.nc .ngc .tap "
                 ".gcode .cnc: Fanuc G06.2, LinuxCNC G6.2, G5.2), DXF splines (.dxf). A file of several curves is a "
                 "path: its segments run in order, and the JSON gives totals")
      ->required()
      ->delimiter(',');
  app.add_option("--format", format_name, "Read every --curve file as json, gcode or dxf, whatever its extension");
  app.add_option("--variant", variant_names, "Interpolator(s): taylor1, taylor2, chord-limited, taylor2-accel, predictor-corrector, "
                 "chord-exact, lookahead (jerk-limited, needs --accel and --jerk), batched (SIMD lanes, one per curve x feed "
                 "x period), or all (every scalar variant but lookahead)")
      ->required()->delimiter(',');
  app.add_option("--feed", feeds, "Commanded feed(s) V_c, mm/s")->required()->delimiter(',');
  app.add_option("--period", periods, "Interpolation period(s) T, s (e.g. 0.001 = 1 ms)")->required()->delimiter(',');
  auto* tol_opt = app.add_option("--chord-tol", chord_tol,
                                 "Chord tolerance e_max, mm: limits chord-limited's feed (required by it) and counts "
                                 "steps over it for every variant");
  app.add_option("--scalar", scalars, "Scalar type(s) the core runs in: double, float (default double)")
      ->delimiter(',');
  app.add_option("--json", json_out, "Write the metrics as JSON to this file (one object, or {\"runs\": [...]})");
  app.add_option("--trace", trace_out,
                 "Write a per-period CSV (k,u_start,u_end,x,y,z,feed_mm_s,arc_mm,chord_mm); with several runs, "
                 "one file each, named after the run");
  app.add_option("--markdown", markdown_out, "Write the table as Markdown to this file");
  app.add_option("--geometry", geometry_out,
                 "Write the curve itself as CSV (u,x,y,z,curvature_per_mm,speed_mm_per_u; --geometry-samples + knots, "
                 "from the reference); with several curves, one file each, named after the curve");
  app.add_option("--geometry-samples", geometry_samples, "Parameter samples in --geometry (default 4000)")
      ->check(CLI::Range(2, 10000000));
  auto* max_chord_opt =
      app.add_option("--max-chord-error", max_chord, "Exit 1 if any step's chord error exceeds this, mm");
  auto* max_fluct_opt = app.add_option("--max-feed-fluctuation", max_fluct,
                                       "Exit 1 if any full step's |arc/(V T) - 1| exceeds this (dimensionless)");
  double max_accel = 0, max_jerk = 0, normal_accel = 0, start_feed = 0, end_feed = 0;
  auto* accel_opt = app.add_option("--accel", max_accel,
                                   "A_max, tangential acceleration, mm/s^2: lookahead plans under it (required by it) "
                                   "and its run fails (exit 1) if any period's exceeds 1.01 A_max");
  auto* jerk_opt = app.add_option("--jerk", max_jerk,
                                  "J_max, tangential jerk, mm/s^3: lookahead plans under it (required by it) and its "
                                  "run fails if any period's exceeds 1.05 J_max");
  auto* normal_opt = app.add_option("--normal-accel", normal_accel,
                                    "A_n,max, normal acceleration, mm/s^2: lookahead's feed limit sqrt(A_n rho); its "
                                    "run fails above 1.01 A_n,max");
  auto* start_opt = app.add_option("--start-feed", start_feed, "lookahead: feed at the start, mm/s (default 0)");
  auto* end_opt = app.add_option("--end-feed", end_feed, "lookahead: feed at the end, mm/s (default 0)");
  app.add_option("--threads", threads, "Threads measuring steps (default: all hardware threads)");
  app.add_flag("--quiet", quiet, "No table on stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "nurbs-verify: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }

  std::vector<nurbs_verify::VerifiedRun> runs;
  std::vector<nurbs_io::LoadedCurve> curves;
  std::map<std::string, SegmentOf> segment_of;  // by curve name
  try {
    require_positive(feeds, "--feed", "mm/s");
    require_positive(periods, "--period", "s");
    if (*tol_opt) require_positive({chord_tol}, "--chord-tol", "mm");
    if (*max_chord_opt) require_positive({max_chord}, "--max-chord-error", "mm");
    if (*max_fluct_opt) require_positive({max_fluct}, "--max-feed-fluctuation", "dimensionless");
    if (*accel_opt) require_positive({max_accel}, "--accel", "mm/s^2");
    if (*jerk_opt) require_positive({max_jerk}, "--jerk", "mm/s^3");
    if (*normal_opt) require_positive({normal_accel}, "--normal-accel", "mm/s^2");
    for (auto [opt, value, name] : {std::tuple{start_opt, start_feed, "--start-feed"}, std::tuple{end_opt, end_feed, "--end-feed"}}) {
      if (!*opt) continue;
      if (!std::isfinite(value) || value < 0) throw BadInput(std::string(name) + ": must be a finite number >= 0 mm/s (got " + std::to_string(value) + ")");
      for (double feed : feeds)
        if (value > feed) throw BadInput(std::string(name) + ": " + std::to_string(value) + " mm/s is above --feed " + std::to_string(feed));
    }
    std::vector<nurbs::Variant> variants;
    bool batched = false;
    for (const auto& name : variant_names) {
      if (name == "all") {
        variants.insert(variants.end(), nurbs::kAllVariants.begin(), nurbs::kAllVariants.end());
        continue;
      }
      if (name == "batched") {
        if (!*tol_opt) throw BadInput("--variant batched needs --chord-tol MM");
        batched = true;
        continue;
      }
      const auto v = nurbs::parse_variant(name);
      if (!v) throw BadInput("--variant: unknown variant '" + name +
                       "' (taylor1, taylor2, chord-limited, taylor2-accel, predictor-corrector, chord-exact, lookahead, batched, all)");
      if (nurbs::variant_needs_motion_limits(*v) && !(*accel_opt && *jerk_opt))
        throw BadInput("--variant " + name + " needs --accel MM_S2 and --jerk MM_S3");
      if (nurbs::variant_needs_chord_tolerance(*v) && !*tol_opt)
        throw BadInput("--variant " + name + " needs --chord-tol MM");
      variants.push_back(*v);
    }
    std::vector<nurbs_verify::CoreScalar> scalar_types;
    for (const auto& s : scalars) {
      if (s == "double") scalar_types.push_back(nurbs_verify::CoreScalar::kDouble);
      else if (s == "float") scalar_types.push_back(nurbs_verify::CoreScalar::kFloat);
      else throw BadInput("--scalar: unknown scalar type '" + s + "' (double, float)");
    }

    std::optional<nurbs_io::ToolpathFormat> format;
    if (!format_name.empty()) {
      format = nurbs_io::parse_toolpath_format(format_name);
      if (!format) throw BadInput("--format: unknown format '" + format_name + "' (json, gcode, dxf)");
    }
    for (const auto& f : curve_files) {
      try {
        nurbs_io::Toolpath path = nurbs_io::load_toolpath(f, format);
        const std::size_t count = path.segments.size();
        for (std::size_t k = 0; k < count; ++k) {
          segment_of[path.segments[k].data.name] = SegmentOf{f, k + 1, count};
          curves.push_back(std::move(path.segments[k]));
        }
      } catch (const nurbs_io::CurveFileError& e) {
        throw BadInput(e.what());
      }
    }

    if (!geometry_out.empty()) {
      for (const auto& curve : curves) {
        const std::string path = geometry_path(geometry_out, curve.data.name, curves.size() > 1);
        std::ofstream out(path);
        nurbs_verify::write_geometry(out, nurbs_verify::make_reference(curve.data), geometry_samples);
        if (!out) throw BadInput("--geometry: cannot write '" + path + "'");
      }
    }

    if (batched) {
      for (auto scalar : scalar_types)
        if (scalar != nurbs_verify::CoreScalar::kDouble) throw BadInput("--variant batched runs in double only (--scalar double)");
      std::fprintf(stderr, "nurbs-verify: batched: %s, %zu lanes of double\n", nurbs::batched_target_name(),
                   nurbs::batched_lane_width());
    }
    const bool tty = isatty(STDERR_FILENO) != 0;
    const std::size_t total = curves.size() * (variants.size() + (batched ? 1 : 0)) * feeds.size() * periods.size() *
                              scalar_types.size();
    for (const auto& curve : curves) {
      const nurbs_verify::ReferenceCurve reference = nurbs_verify::make_reference(curve.data);
      for (auto v : variants)
        for (double feed : feeds)
          for (double period : periods)
            for (auto scalar : scalar_types) {
              nurbs_verify::RunConfig cfg;
              cfg.variant = v;
              cfg.feed_mm_s = feed;
              cfg.period_s = period;
              if (*tol_opt) cfg.chord_tol_mm = chord_tol;
              cfg.scalar = scalar;
              cfg.max_accel_mm_s2 = max_accel;
              cfg.max_jerk_mm_s3 = max_jerk;
              cfg.normal_accel_mm_s2 = normal_accel;
              cfg.start_feed_mm_s = start_feed;
              cfg.end_feed_mm_s = end_feed;
              const std::size_t index = runs.size() + 1;
              nurbs_verify::Progress progress;
              if (tty)
                progress = [&](std::size_t done, std::size_t n) {
                  std::fprintf(stderr, "\r[%zu/%zu] %s %s %g mm/s: %zu/%zu steps   ", index, total,
                               curve.data.name.c_str(), nurbs::variant_name(v), feed, done, n);
                  if (done == n) std::fprintf(stderr, "\r%*s\r", 79, "");
                };
              try {
                runs.push_back(nurbs_verify::verify_run(curve, reference, cfg, threads, progress));
              } catch (const std::invalid_argument& e) {  // e.g. a start feed the curve cannot keep
                throw BadInput(curve.path + ": --variant " + nurbs::variant_name(v) + ": " + e.what());
              }
            }
    }
    if (batched) {
      // Every curve x feed x period is one lane; all lanes run together in one batched
      // interpolator, and each lane is then measured like any other run.
      std::vector<const nurbs_io::LoadedCurve*> lane_curves;
      std::vector<nurbs_verify::RunConfig> lane_configs;
      for (const auto& curve : curves)
        for (double feed : feeds)
          for (double period : periods) {
            nurbs_verify::RunConfig cfg;
            cfg.variant = nurbs::Variant::kChordLimited;
            cfg.batched = true;
            cfg.feed_mm_s = feed;
            cfg.period_s = period;
            cfg.chord_tol_mm = chord_tol;
            lane_curves.push_back(&curve);
            lane_configs.push_back(cfg);
          }
      auto lane_periods = nurbs_verify::run_batched(lane_curves, lane_configs);
      for (std::size_t i = 0; i < lane_curves.size(); ++i) {
        const auto reference = nurbs_verify::make_reference(lane_curves[i]->data);
        runs.push_back(nurbs_verify::verify_periods(*lane_curves[i], reference, lane_configs[i],
                                                    std::move(lane_periods[i]), threads));
      }
    }
  } catch (const BadInput& e) {
    std::cerr << "nurbs-verify: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "nurbs-verify: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "nurbs-verify: run failed: " << e.what() << "\n";
    return kExitGateFailed;
  }

  if (!quiet) {
    nurbs_verify::print_table(std::cout, runs);
    nurbs_verify::print_motion(std::cout, runs);
  }

  if (!markdown_out.empty()) {
    std::ofstream out(markdown_out);
    nurbs_verify::print_markdown(out, runs);
    if (!out) {
      std::cerr << "nurbs-verify: --markdown: cannot write '" << markdown_out << "'\n";
      return kExitBadInput;
    }
  }
  // The runs of a multi-curve file under one configuration form a path: one trace for all
  // its segments (the segment column tells them apart) and totals in the JSON.
  auto segment = [&](const nurbs_verify::VerifiedRun& r) {
    const auto it = segment_of.find(r.curve_name);
    return it == segment_of.end() ? SegmentOf{r.curve_path, 1, 1} : it->second;
  };
  auto trace_file = [&](const nurbs_verify::VerifiedRun& r) {
    const SegmentOf s = segment(r);
    if (s.count == 1) return trace_path(trace_out, r, runs.size() > 1);
    nurbs_verify::VerifiedRun named;  // the path's name in place of the segment's
    named.curve_name = nurbs_io::path_stem(s.file);
    named.config = r.config;
    return trace_path(trace_out, named, true);
  };
  if (!trace_out.empty()) {
    std::map<std::string, std::ofstream> open;
    for (const auto& r : runs) {
      const std::string path = trace_file(r);
      auto [it, fresh] = open.try_emplace(path);
      if (fresh) it->second.open(path);
      nurbs_verify::write_trace(it->second, r, segment(r).index, fresh);
      if (!it->second) {
        std::cerr << "nurbs-verify: --trace: cannot write '" << path << "'\n";
        return kExitBadInput;
      }
    }
  }

  if (!json_out.empty()) {
    nlohmann::json doc;
    // Each run names the files written beside it, so nurbs-report finds its trace and
    // the curve's geometry from the JSON alone.
    auto with_files = [&](const nurbs_verify::VerifiedRun& r) {
      nlohmann::json j = nurbs_verify::run_to_json(r);
      const SegmentOf s = segment(r);
      if (s.count > 1) {
        j["toolpath_file"] = s.file;
        j["segment"] = s.index;
        j["segments"] = s.count;
      }
      if (!trace_out.empty()) j["trace_file"] = trace_file(r);
      if (!geometry_out.empty()) j["geometry_file"] = geometry_path(geometry_out, r.curve_name, curve_files.size() > 1);
      return j;
    };
    if (runs.size() == 1) {
      doc = with_files(runs.front());
    } else {
      doc["runs"] = nlohmann::json::array();
      for (const auto& r : runs) doc["runs"].push_back(with_files(r));
    }
    // Totals per path (a file of several curves, under one configuration), in file order.
    std::map<std::string, std::size_t> path_index;
    nlohmann::json paths = nlohmann::json::array();
    std::vector<double> rms_sum;  // sum of steps * rms^2 per path
    for (const auto& r : runs) {
      const SegmentOf s = segment(r);
      if (s.count == 1) continue;
      const std::string key = path_key(s.file, r.config);
      auto [it, fresh] = path_index.try_emplace(key, paths.size());
      const auto& m = r.metrics;
      if (fresh) {
        nlohmann::json p;
        p["toolpath_file"] = s.file;
        p["variant"] = nurbs_verify::run_variant_name(r.config);
        p["scalar"] = nurbs_verify::scalar_name(r.config.scalar);
        p["feed_mm_s"] = r.config.feed_mm_s;
        p["period_s"] = r.config.period_s;
        p["chord_tol_mm"] = r.config.chord_tol_mm ? nlohmann::json(*r.config.chord_tol_mm) : nlohmann::json(nullptr);
        p["segments"] = 0;
        p["steps"] = 0;
        p["duration_s"] = 0.0;
        p["arc_length_mm"] = 0.0;
        p["chord_error_max_mm"] = 0.0;
        p["feed_fluctuation_max"] = 0.0;
        p["steps_over_tol"] = r.metrics.steps_over_tol ? nlohmann::json(0) : nlohmann::json(nullptr);
        paths.push_back(p);
        rms_sum.push_back(0.0);
      }
      nlohmann::json& p = paths[it->second];
      p["segments"] = p["segments"].get<std::size_t>() + 1;
      p["steps"] = p["steps"].get<std::size_t>() + m.steps;
      p["duration_s"] = p["duration_s"].get<double>() + m.duration_s;
      p["arc_length_mm"] = p["arc_length_mm"].get<double>() + m.arc_length_mm;
      p["chord_error_max_mm"] = std::max(p["chord_error_max_mm"].get<double>(), m.chord_error_max_mm);
      p["feed_fluctuation_max"] = std::max(p["feed_fluctuation_max"].get<double>(), m.feed_fluctuation_max);
      if (m.steps_over_tol) p["steps_over_tol"] = p["steps_over_tol"].get<std::size_t>() + *m.steps_over_tol;
      rms_sum[it->second] += static_cast<double>(m.steps) * m.chord_error_rms_mm * m.chord_error_rms_mm;
      p["chord_error_rms_mm"] = std::sqrt(rms_sum[it->second] / p["steps"].get<double>());
      if (!trace_out.empty()) p["trace_file"] = trace_file(r);
    }
    if (!paths.empty()) doc["paths"] = paths;
    doc["context"] = nurbs_verify::run_context();
    std::ofstream out(json_out);
    out << doc.dump(1) << "\n";
    if (!out) {
      std::cerr << "nurbs-verify: --json: cannot write '" << json_out << "'\n";
      return kExitBadInput;
    }
  }
  int status = 0;
  for (const auto& r : runs) {
    const auto& m = r.metrics;
    const std::string what = r.curve_name + " " + nurbs_verify::run_variant_name(r.config) + " " +
                             nurbs_verify::scalar_name(r.config.scalar) + " at " + std::to_string(r.config.feed_mm_s) +
                             " mm/s";
    if (*max_chord_opt && m.chord_error_max_mm > max_chord) {
      std::cerr << "nurbs-verify: FAIL " << what << ": chord error " << m.chord_error_max_mm
                << " mm exceeds --max-chord-error " << max_chord << " mm\n";
      status = kExitGateFailed;
    }
    if (r.config.variant == nurbs::Variant::kLookahead && !r.config.batched) {
      for (const auto& failure : nurbs_verify::motion_failures(r)) {
        std::cerr << "nurbs-verify: FAIL " << what << ": " << failure << "\n";
        status = kExitGateFailed;
      }
    }
    if (*max_fluct_opt && m.feed_fluctuation_max > max_fluct) {
      std::cerr << "nurbs-verify: FAIL " << what << ": feed fluctuation " << m.feed_fluctuation_max
                << " exceeds --max-feed-fluctuation " << max_fluct << "\n";
      status = kExitGateFailed;
    }
  }
  return status;
}
