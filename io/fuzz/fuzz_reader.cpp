// libFuzzer harness of one reader (NURBS_FUZZ_READER: 0 curve JSON, 1 G-code, 2 DXF, 3 position
// stream, 4 rs274's canonical-move listing). Any input must end in a curve (a stream) or in a
// CurveFileError (StreamError); anything else (a crash, a sanitizer report, another exception,
// a leak, a hang) is a finding. Accepted curves are also evaluated across their domain, so a
// reader that lets through a curve the core cannot evaluate is a finding too; accepted streams
// must hold finite samples.
#include <cstddef>
#include <cstdint>
#include <string>

#include <cmath>
#include <cstdlib>

#include "nurbs/evaluate.hpp"
#include "nurbs_io/canonical_moves.hpp"
#include "nurbs_io/position_stream.hpp"
#include "nurbs_io/toolpath.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
#if NURBS_FUZZ_READER == 3
  // The first byte picks the form: odd, halsampler's table through ci/linuxcnc's column map; even, CSV.
  nurbs_io::StreamFormat format;
  if (size && (data[0] & 1)) format = {{"tag", "x_um", "y_um", "z_um", "v", "line", "type"}, 0.001};
  try {
    const auto s = nurbs_io::parse_position_stream(text, "fuzz.csv", format);
    for (const auto& q : s.samples)
      if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) std::abort();
    if (!(s.period_s > 0) || s.samples.size() < nurbs_io::kMinStreamSamples) std::abort();
  } catch (const nurbs_io::StreamError&) {
  }
  return 0;
#endif
  try {
    nurbs_io::Toolpath path;
#if NURBS_FUZZ_READER == 0
    path.segments.push_back(nurbs_io::parse_curve(text, "fuzz.json"));
#elif NURBS_FUZZ_READER == 1
    path = nurbs_io::parse_gcode(text, "fuzz.nc");
#elif NURBS_FUZZ_READER == 4
    path = nurbs_io::parse_canonical_moves(text, "fuzz.ngc");
#else
    path = nurbs_io::parse_dxf(text, "fuzz.dxf");
#endif
    volatile double sink = 0;  // keeps the evaluations
    for (const auto& s : path.segments) {
      const auto& c = s.curve;
      for (int i = 0; i <= 4; ++i)
        sink = sink + nurbs::derivatives<2>(c, c.u_begin() + (c.u_end() - c.u_begin()) * i / 4)[1].x;
    }
  } catch (const nurbs_io::CurveFileError&) {
  }
  return 0;
}
