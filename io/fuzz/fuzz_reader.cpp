// libFuzzer harness of one reader (NURBS_FUZZ_READER: 0 curve JSON, 1 G-code, 2 DXF). Any
// input must end in a curve or in a CurveFileError; anything else (a crash, a sanitizer
// report, another exception, a leak, a hang) is a finding. Accepted curves are also
// evaluated across their domain, so a reader that lets through a curve the core cannot
// evaluate is a finding too.
#include <cstddef>
#include <cstdint>
#include <string>

#include "nurbs/evaluate.hpp"
#include "nurbs_io/toolpath.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    nurbs_io::Toolpath path;
#if NURBS_FUZZ_READER == 0
    path.segments.push_back(nurbs_io::parse_curve(text, "fuzz.json"));
#elif NURBS_FUZZ_READER == 1
    path = nurbs_io::parse_gcode(text, "fuzz.nc");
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
