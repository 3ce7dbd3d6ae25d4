#include "realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace nurbs_cyclic {
namespace {

/// Writes every page of a stack buffer (volatile: the writes are kept).
[[gnu::noinline]] void prefault_stack() {
  volatile unsigned char buffer[kStackPrefaultBytes];
  for (std::size_t i = 0; i < sizeof buffer; i += 4096) buffer[i] = 0;
}

}  // namespace

RealtimeObtained enter_realtime(const RealtimeRequest& request) {
  RealtimeObtained got;
  if (request.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(request.cpu, &set);
    if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set); rc == 0)
      got.cpu = request.cpu;
    else
      got.refusals.push_back("CPU " + std::to_string(request.cpu) + ": " + std::strerror(rc));
  }
  if (request.realtime) {
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer maps terabytes of shadow memory: locking it would exhaust the machine.
    got.refusals.push_back("mlockall: skipped under AddressSanitizer (its shadow memory cannot be locked)");
#else
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
      got.memory_locked = true;
    else
      got.refusals.push_back(std::string("mlockall: ") + std::strerror(errno));
#endif
    sched_param param{};
    param.sched_priority = request.priority;
    if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc == 0) {
      got.policy = "SCHED_FIFO";
      got.priority = request.priority;
    } else {
      got.refusals.push_back("SCHED_FIFO priority " + std::to_string(request.priority) + ": " + std::strerror(rc));
    }
  }
  prefault_stack();
  return got;
}

}  // namespace nurbs_cyclic
