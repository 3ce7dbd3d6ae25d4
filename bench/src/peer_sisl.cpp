// SINTEF SISL: s1221 evaluates a B-spline curve and its derivatives (rational curves by
// their homogeneous coefficients, ikind = 2). SISL allocates inside s1221 for rational
// curves; the benchmark counts it.
#include <sisl.h>

#include <stdexcept>

#include "peers.hpp"

namespace bench {
namespace {

class SislCurve final : public PeerCurve {
 public:
  explicit SislCurve(const nurbs_io::CurveData& d) {
    std::vector<double> coef;
    for (std::size_t i = 0; i < d.control_points.size(); ++i) {
      const double w = d.weights[i];
      const auto& p = d.control_points[i];
      coef.insert(coef.end(), {p.x * w, p.y * w, p.z * w, w});
    }
    std::vector<double> knots = d.knots;
    curve_ = newCurve(static_cast<int>(d.control_points.size()), d.degree + 1, knots.data(), coef.data(), 2, 3, 1);
    if (!curve_) throw std::runtime_error("SISL newCurve failed");
  }
  ~SislCurve() override { freeCurve(curve_); }

  nurbs::Derivatives<2, double> derivatives(double u) override {
    double out[9];
    int stat = 0;
    s1221(curve_, 2, u, &left_, out, &stat);
    return {nurbs::Vec3<double>(out[0], out[1], out[2]), nurbs::Vec3<double>(out[3], out[4], out[5]),
            nurbs::Vec3<double>(out[6], out[7], out[8])};
  }

 private:
  SISLCurve* curve_ = nullptr;
  int left_ = 0;  // SISL's knot-interval hint, kept between calls as a controller would
};

}  // namespace

std::unique_ptr<PeerCurve> make_sisl(const nurbs_io::CurveData& d) { return std::make_unique<SislCurve>(d); }

}  // namespace bench
