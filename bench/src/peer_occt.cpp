// OpenCASCADE: Geom_BSplineCurve::D2 (evaluates from the poles each call) and
// GeomAdaptor_Curve::D2 (caches the span's polynomial between calls, like our core).
#include <GeomAdaptor_Curve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include "peers.hpp"

namespace bench {
namespace {

Handle(Geom_BSplineCurve) make_bspline(const nurbs_io::CurveData& d) {
  const int n = static_cast<int>(d.control_points.size());
  TColgp_Array1OfPnt poles(1, n);
  TColStd_Array1OfReal weights(1, n);
  for (int i = 0; i < n; ++i) {
    const auto& p = d.control_points[static_cast<std::size_t>(i)];
    poles.SetValue(i + 1, gp_Pnt(p.x, p.y, p.z));
    weights.SetValue(i + 1, d.weights[static_cast<std::size_t>(i)]);
  }
  std::vector<double> knots;
  std::vector<int> mults;
  for (double k : d.knots) {
    if (!knots.empty() && knots.back() == k)
      ++mults.back();
    else {
      knots.push_back(k);
      mults.push_back(1);
    }
  }
  TColStd_Array1OfReal k(1, static_cast<int>(knots.size()));
  TColStd_Array1OfInteger m(1, static_cast<int>(knots.size()));
  for (std::size_t i = 0; i < knots.size(); ++i) {
    k.SetValue(static_cast<int>(i) + 1, knots[i]);
    m.SetValue(static_cast<int>(i) + 1, mults[i]);
  }
  return new Geom_BSplineCurve(poles, weights, k, m, d.degree);
}

nurbs::Derivatives<2, double> to_derivatives(const gp_Pnt& p, const gp_Vec& v1, const gp_Vec& v2) {
  return {nurbs::Vec3<double>(p.X(), p.Y(), p.Z()), nurbs::Vec3<double>(v1.X(), v1.Y(), v1.Z()),
          nurbs::Vec3<double>(v2.X(), v2.Y(), v2.Z())};
}

class OcctBSpline final : public PeerCurve {
 public:
  explicit OcctBSpline(const nurbs_io::CurveData& d) : curve_(make_bspline(d)) {}
  nurbs::Derivatives<2, double> derivatives(double u) override {
    gp_Pnt p;
    gp_Vec v1, v2;
    curve_->D2(u, p, v1, v2);
    return to_derivatives(p, v1, v2);
  }

 private:
  Handle(Geom_BSplineCurve) curve_;
};

class OcctAdaptor final : public PeerCurve {
 public:
  explicit OcctAdaptor(const nurbs_io::CurveData& d) : curve_(make_bspline(d)), adaptor_(curve_) {}
  nurbs::Derivatives<2, double> derivatives(double u) override {
    gp_Pnt p;
    gp_Vec v1, v2;
    adaptor_.D2(u, p, v1, v2);
    return to_derivatives(p, v1, v2);
  }

 private:
  Handle(Geom_BSplineCurve) curve_;
  GeomAdaptor_Curve adaptor_;
};

}  // namespace

std::unique_ptr<PeerCurve> make_occt_bspline(const nurbs_io::CurveData& d) { return std::make_unique<OcctBSpline>(d); }
std::unique_ptr<PeerCurve> make_occt_adaptor(const nurbs_io::CurveData& d) { return std::make_unique<OcctAdaptor>(d); }

}  // namespace bench
