// nurbs-bench-stream: how fast `nurbs-verify --recorded` measures a stream against its program
// (issue #47), in samples per second for each kind of move: a polyline of 10^5 G1 chords, a
// program of 10^4 circular arcs, of 10^4 helical arcs (turns of kHelixRadiusMm rising
// kHelixRiseMm each), and the bundled butterfly NURBS, each with a stream 3 um off it
// at 100 mm/s and T = 1 ms. The whole measurement is timed: matching, certified distances, each
// move's steps and the program's figures, folded (no records kept), on --threads threads.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "nurbs_verify/recorded.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kOffsetMm = 3e-3;     // the stream's distance beside the path
constexpr double kHelixRiseMm = 5;     // the helices' rise a turn
constexpr double kHelixRadiusMm = 50;  // and their radius (the circles' of one turn is metres: its
                                       // coordinates' rounding, 4e-12 mm, is wider than a decision)

enum class Moves { kLines, kArcs, kHelices };

/// `turns` turns of a circle of radius r as n G1 chords, n G3 arcs or n G3 helical arcs (rising
/// `rise` a turn), at F6000, under G64 P0.01.
nurbs_io::Toolpath circle_program(int n, double r, Moves moves, double rise = 0, double turns = 1) {
  std::string text = "G21 G90 G17 G64 P0.01 F6000\n";
  char line[200];
  std::snprintf(line, sizeof line, "G0 X%.12f Y0 Z0\n", r);
  text += line;
  for (int i = 1; i <= n; ++i) {
    const double a = 2 * kPi * turns * i / n, b = 2 * kPi * turns * (i - 1) / n;
    if (moves == Moves::kLines)
      std::snprintf(line, sizeof line, "G1 X%.12f Y%.12f\n", r * std::cos(a), r * std::sin(a));
    else
      std::snprintf(line, sizeof line, "G3 X%.12f Y%.12f Z%.12f I%.12f J%.12f\n", r * std::cos(a), r * std::sin(a),
                    rise * turns * i / n, -r * std::cos(b), -r * std::sin(b));
    text += line;
  }
  return nurbs_io::parse_gcode(text, "circle.ngc");
}

/// `samples` samples at equal angles round `turns` turns of the circle, kOffsetMm outside it,
/// rising `rise` a turn (a helix's: each sample kOffsetMm from it, at its own angle).
nurbs_io::PositionStream circle_stream(std::size_t samples, double r, double rise = 0, double turns = 1) {
  nurbs_io::PositionStream s;
  s.path = "beside.csv";
  s.period_s = 1e-3;
  for (std::size_t k = 0; k < samples; ++k) {
    const double a = 2 * kPi * turns * static_cast<double>(k) / static_cast<double>(samples - 1);
    s.samples.push_back(nurbs_io::StreamSample{
        (r + kOffsetMm) * std::cos(a), (r + kOffsetMm) * std::sin(a), rise * a / (2 * kPi), {}, {}});
  }
  return s;
}

void measure(const char* kind, const nurbs_io::Toolpath& program, const nurbs_io::PositionStream& stream,
             unsigned threads) {
  nurbs_verify::RecordedSettings settings;
  settings.keep_records = false;
  settings.feed_mm_s = 100;
  settings.coverage_gap_mm = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = nurbs_verify::verify_recorded(program, stream, settings, threads);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-8s %7zu moves %8zu samples  %8.3f s  %10.0f samples/s  contour max %.6f um, %zu failures\n", kind,
              program.segments.size(), stream.samples.size(), s, static_cast<double>(stream.samples.size()) / s,
              r.contour_max_mm * 1e3, nurbs_verify::recorded_failures(r).size());
  for (const auto& f : nurbs_verify::recorded_failures(r)) std::printf("  %s\n", f.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nurbs-bench-stream: samples per second of nurbs-verify --recorded, per kind of move"};
  unsigned threads = 2;
  std::size_t samples = 1000000;
  std::string curve;
  app.add_option("--threads", threads, "threads (0: every hardware thread)")->capture_default_str();
  app.add_option("--samples", samples, "samples of the line, arc and helix streams")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{2}, std::size_t{1} << 23));
  app.add_option("--curve", curve, "a NURBS curve file for the third row (its own run's positions, 3 um off)");
  CLI11_PARSE(app, argc, argv);
  // The stream's circle at just under 100 mm/s and 1 ms (0.0999 mm a sample), the path's inside it.
  const double r = static_cast<double>(samples - 1) * 0.0999 / (2 * kPi) - kOffsetMm;
  measure("lines", circle_program(100000, r, Moves::kLines), circle_stream(samples, r), threads);
  measure("arcs", circle_program(10000, r, Moves::kArcs), circle_stream(samples, r), threads);
  const double turns = static_cast<double>(samples - 1) * 0.0999 / (2 * kPi * (kHelixRadiusMm + kOffsetMm));
  measure("helices", circle_program(10000, kHelixRadiusMm, Moves::kHelices, kHelixRiseMm, turns),
          circle_stream(samples, kHelixRadiusMm, kHelixRiseMm, turns), threads);
  if (!curve.empty()) {
    const nurbs_io::Toolpath program = nurbs_io::load_toolpath(curve);
    // Its points at even parameters (the reference's), 3 um along the y axis.
    const nurbs_verify::ReferenceCurve ref = nurbs_verify::make_reference(program.segments.at(0).data);
    nurbs_io::PositionStream s;
    s.path = "nurbs.csv";
    s.period_s = 1e-3;
    const std::size_t n = 20000;
    for (std::size_t k = 0; k < n; ++k) {
      const auto p = ref.point(ref.u_begin() + (ref.u_end() - ref.u_begin()) * static_cast<double>(k) / (n - 1));
      s.samples.push_back(nurbs_io::StreamSample{
          p.x.convert_to<double>(), p.y.convert_to<double>() + kOffsetMm, p.z.convert_to<double>(), {}, {}});
    }
    measure("nurbs", program, s, threads);
  }
  return 0;
}
