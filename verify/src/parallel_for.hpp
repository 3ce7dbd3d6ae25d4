#pragma once
// The one thread pool of nurbs-verify's measurements: independent jobs (steps, samples) spread
// over threads, a few indices at a time.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <system_error>
#include <thread>
#include <vector>

namespace nurbs_verify {

/// Runs job(i) for every i in [0, n) over `threads` threads (0: every hardware thread; fewer
/// if the system starts fewer), `chunk` indices at a time. `progress(done, n)`, when given, is
/// called from the calling thread every 200 ms and once at the end.
template <class Job>
void parallel_for(std::size_t n, unsigned threads, std::size_t chunk, const Job& job,
                  const std::function<void(std::size_t, std::size_t)>& progress = {}) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  std::atomic<std::size_t> next{0}, done{0};
  auto worker = [&] {
    for (;;) {
      const std::size_t first = next.fetch_add(chunk);
      if (first >= n) return;
      const std::size_t last = std::min(n, first + chunk);
      for (std::size_t i = first; i < last; ++i) job(i);
      done += last - first;
    }
  };
  // One thread's worth of work runs on the calling thread: a thread started per short job (a
  // move of a few samples, 10^5 of them in a CAM program) costs more than the job.
  if (threads == 1 || n <= chunk) {
    worker();
    if (progress) progress(n, n);
    return;
  }
  std::vector<std::thread> pool;
  try {
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  } catch (const std::system_error&) {  // the system starts fewer threads: go on with those
    if (pool.empty()) worker();
  }
  if (progress) {
    while (done.load() < n) {
      progress(done.load(), n);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    progress(n, n);
  }
  for (auto& t : pool) t.join();
}

}  // namespace nurbs_verify
