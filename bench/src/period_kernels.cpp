// nurbs-period-kernels: runs N periods of one variant on one curve and nothing else, for
// instruction counting under callgrind (ci/instruction-gate). Instructions per period are
// (count at N) - (count at 0), divided by N, so start-up and curve loading cancel out.
//
//   nurbs-period-kernels VARIANT CURVE_FILE N

#include <cstdio>
#include <cstdlib>
#include <string>

#include "nurbs/nurbs.hpp"
#include "nurbs_io/curve_file.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: nurbs-period-kernels VARIANT CURVE_FILE PERIODS\n");
    return 2;
  }
  const auto variant = nurbs::parse_variant(argv[1]);
  if (!variant) {
    std::fprintf(stderr, "nurbs-period-kernels: unknown variant '%s'\n", argv[1]);
    return 2;
  }
  try {
    const auto loaded = nurbs_io::load_curve(argv[2]);
    const long periods = std::strtol(argv[3], nullptr, 10);
    auto interp =
        nurbs::make_interpolator(*variant, loaded.curve, nurbs::InterpolationSettings<double>{100.0, 1e-3, 1e-3});
    double checksum = 0;
    for (long k = 0; k < periods; ++k) {
      const auto p = interp->step();
      checksum += p.position.x;
      if (p.status != nurbs::StepStatus::kFull) interp->reset();
    }
    std::printf("%.17g\n", checksum);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nurbs-period-kernels: %s\n", e.what());
    return 2;
  }
  return 0;
}
