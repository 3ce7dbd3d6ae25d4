#include "nurbs_plugin/isolated_child.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "nurbs_verify/gates.hpp"

// AddressSanitizer's runtime, when this process runs under it (gcc and clang alike define it).
extern "C" void __asan_init() __attribute__((weak));

namespace nurbs_plugin {
namespace {
bool g_in_child = false;
}  // namespace

pid_t fork_isolated_child(int fds[2]) {
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("--isolate: pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("--isolate: fork: ") + std::strerror(errno));
  if (pid == 0) {
    close(fds[0]);
    g_in_child = true;
    setpgid(0, 0);       // a group of its own: what the plug-in forks ends with it (end_isolated_child)
    if (!__asan_init) {  // ASan's shadow memory alone is larger than any such limit
      const rlimit memory{nurbs_verify::gates::kPluginIsolateAddressSpaceBytes,
                          nurbs_verify::gates::kPluginIsolateAddressSpaceBytes};
      setrlimit(RLIMIT_AS, &memory);
    }
    return 0;
  }
  close(fds[1]);
  setpgid(pid, pid);  // as the child does: whichever runs first
  return pid;
}

bool in_isolated_child() noexcept { return g_in_child; }

int end_isolated_child(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ::kill(-pid, SIGKILL);  // the group outlives its leader while a member lives; none is left
  return status;
}

}  // namespace nurbs_plugin
