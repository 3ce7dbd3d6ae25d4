// Which peers this binary has: the NURBS_HAVE_* definitions come from bench/CMakeLists.txt.
#include "peers.hpp"

namespace bench {

std::unique_ptr<PeerCurve> make_sisl(const nurbs_io::CurveData&);
std::unique_ptr<PeerCurve> make_occt_bspline(const nurbs_io::CurveData&);
std::unique_ptr<PeerCurve> make_occt_adaptor(const nurbs_io::CurveData&);
std::unique_ptr<PeerCurve> make_eigen(const nurbs_io::CurveData&);

std::vector<PeerFactory> available_peers() {
  std::vector<PeerFactory> peers;
#ifdef NURBS_HAVE_SISL
  peers.push_back({"sisl", make_sisl});
#endif
#ifdef NURBS_HAVE_OCCT
  peers.push_back({"occt-bspline", make_occt_bspline});
  peers.push_back({"occt-adaptor", make_occt_adaptor});
#endif
#ifdef NURBS_HAVE_EIGEN
  peers.push_back({"eigen", make_eigen});
#endif
  return peers;
}

std::vector<std::string> missing_peers() {
  std::vector<std::string> missing;
#ifndef NURBS_HAVE_SISL
  missing.push_back("sisl");
#endif
#ifndef NURBS_HAVE_OCCT
  missing.push_back("occt");
#endif
#ifndef NURBS_HAVE_EIGEN
  missing.push_back("eigen");
#endif
  return missing;
}

}  // namespace bench
