#include "background_load.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

extern char** environ;

namespace nurbs_cyclic {
namespace {

/// The process group a signal handler must stop if this process is interrupted (-1: none).
volatile sig_atomic_t g_load_group = -1;

extern "C" void stop_load_and_die(int sig) {
  if (g_load_group > 0) kill(-static_cast<pid_t>(g_load_group), SIGKILL);
  signal(sig, SIG_DFL);
  raise(sig);
}

std::string cpu_list(const std::vector<int>& cpus) {
  std::string out;
  for (int c : cpus) out += (out.empty() ? "" : ",") + std::to_string(c);
  return out;
}

}  // namespace

BackgroundLoad::BackgroundLoad(const std::vector<int>& cpus, double seconds) {
  const std::string n = std::to_string(cpus.size());
  std::vector<std::string> args = {"stress-ng",
                                   "--cpu",
                                   n,
                                   "--cache",
                                   n,
                                   "--vm",
                                   n,
                                   "--vm-bytes",
                                   "128M",
                                   "--taskset",
                                   cpu_list(cpus),
                                   "--timeout",
                                   std::to_string(static_cast<long>(std::ceil(seconds))) + "s",
                                   "--quiet"};
  for (const auto& a : args) command_ += (command_.empty() ? "" : " ") + a;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSID);  // its own session: stopped as one group
  const int rc = posix_spawnp(&pid_, "stress-ng", &files, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    pid_ = -1;
    throw LoadError("--load: cannot start stress-ng (Debian's stress-ng; ci/install-deps installs it)");
  }
  g_load_group = pid_;
  signal(SIGINT, stop_load_and_die);
  signal(SIGTERM, stop_load_and_die);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // its workers start, or it fails
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) {
    pid_ = -1;
    g_load_group = -1;
    throw LoadError("--load: stress-ng exited at once (status " + std::to_string(status) + "): " + command_);
  }
}

void BackgroundLoad::stop() noexcept {
  if (pid_ <= 0) return;
  kill(-pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kStopGraceSeconds);
  int status = 0;
  while (waitpid(pid_, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(-pid_, SIGKILL);
      waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(-pid_, SIGKILL);  // a worker that outlived its parent's SIGTERM
  pid_ = -1;
  g_load_group = -1;
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
}

}  // namespace nurbs_cyclic
