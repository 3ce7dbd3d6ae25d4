// Eigen's unsupported Spline (P&T algorithms, non-rational): the homogeneous curve as a
// 4-D spline, the rational part by the quotient rule (P&T eq. 4.8).
#include <unsupported/Eigen/Splines>

#include "peers.hpp"

namespace bench {
namespace {

class EigenCurve final : public PeerCurve {
 public:
  using Spline4 = Eigen::Spline<double, 4>;
  explicit EigenCurve(const nurbs_io::CurveData& d) : spline_(make(d)) {}

  nurbs::Derivatives<2, double> derivatives(double u) override {
    const auto D = spline_.derivatives<2>(u);  // 4 x 3: Aw, Aw', Aw''
    const double w = D(3, 0), w1 = D(3, 1), w2 = D(3, 2);
    nurbs::Derivatives<2, double> C;
    C[0] = nurbs::Vec3<double>(D(0, 0) / w, D(1, 0) / w, D(2, 0) / w);
    C[1] = nurbs::Vec3<double>((D(0, 1) - w1 * C[0].x) / w, (D(1, 1) - w1 * C[0].y) / w, (D(2, 1) - w1 * C[0].z) / w);
    C[2] = nurbs::Vec3<double>((D(0, 2) - 2 * w1 * C[1].x - w2 * C[0].x) / w,
                               (D(1, 2) - 2 * w1 * C[1].y - w2 * C[0].y) / w,
                               (D(2, 2) - 2 * w1 * C[1].z - w2 * C[0].z) / w);
    return C;
  }

 private:
  static Spline4 make(const nurbs_io::CurveData& d) {
    Spline4::KnotVectorType knots(1, static_cast<Eigen::Index>(d.knots.size()));
    for (std::size_t i = 0; i < d.knots.size(); ++i) knots(0, static_cast<Eigen::Index>(i)) = d.knots[i];
    Spline4::ControlPointVectorType ctrls(4, static_cast<Eigen::Index>(d.control_points.size()));
    for (std::size_t i = 0; i < d.control_points.size(); ++i) {
      const double w = d.weights[i];
      const auto& p = d.control_points[i];
      ctrls.col(static_cast<Eigen::Index>(i)) << p.x * w, p.y * w, p.z * w, w;
    }
    return Spline4(knots, ctrls);
  }
  Spline4 spline_;
};

}  // namespace

std::unique_ptr<PeerCurve> make_eigen(const nurbs_io::CurveData& d) { return std::make_unique<EigenCurve>(d); }

}  // namespace bench
