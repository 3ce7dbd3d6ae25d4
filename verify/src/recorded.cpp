#include "nurbs_verify/recorded.hpp"

#include <algorithm>
#include <atomic>
#include <system_error>
#include <thread>

#include "nurbs_verify/arc_length.hpp"
#include "nurbs_verify/chord_error.hpp"
#include "nurbs_verify/foot_point.hpp"

namespace nurbs_verify {

namespace {

/// Runs job(i) for i in [0, n) over `threads` threads (fewer if the system starts fewer).
template <class Job>
void parallel_for(std::size_t n, unsigned threads, const Job& job) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) job(i);
  };
  std::vector<std::thread> pool;
  try {
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  } catch (const std::system_error&) {
    if (pool.empty()) worker();
  }
  for (auto& t : pool) t.join();
}

RealVec3 real(const nurbs_io::StreamSample& s) { return {Real(s.x), Real(s.y), Real(s.z)}; }

}  // namespace

RecordedMeasures measure_recorded(const ReferenceCurve& curve, const std::vector<nurbs_io::StreamSample>& samples,
                                  unsigned threads) {
  const FootPointFinder finder(curve);
  const std::size_t n = samples.size();
  std::vector<Real> feet(n);
  RecordedMeasures m;
  m.u_foot.resize(n);
  m.contour_mm.resize(n);
  parallel_for(n, threads, [&](std::size_t i) {
    const FootPoint f = finder.closest({samples[i].x, samples[i].y, samples[i].z});
    feet[i] = f.u;
    m.u_foot[i] = f.u.convert_to<double>();
    m.contour_mm[i] = f.distance.convert_to<double>();
  });
  const std::size_t steps = n ? n - 1 : 0;
  m.arc_mm.resize(steps);
  m.chord_mm.resize(steps);
  parallel_for(steps, threads, [&](std::size_t k) {
    const Real &a = feet[k], &b = feet[k + 1];
    const Real lo = std::min(a, b), hi = std::max(a, b);
    const Real arc = arc_length(curve, lo, hi).length;
    m.arc_mm[k] = (b < a ? -arc : arc).convert_to<double>();
    m.chord_mm[k] =
        chord_error_to_segment(curve, lo, hi, real(samples[b < a ? k + 1 : k]), real(samples[b < a ? k : k + 1]))
            .distance.convert_to<double>();
  });
  return m;
}

}  // namespace nurbs_verify
