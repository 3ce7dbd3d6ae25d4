#include "nurbs_io/child_process.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>

extern char** environ;

namespace nurbs_io {
namespace {

constexpr std::array kTerminatingSignals = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
constexpr std::size_t kSlots = 8;

/// Process groups of running children (0: free slot); lock-free, so the handler may read them.
std::array<std::atomic<pid_t>, kSlots> g_groups{};

struct RemovalSlot {
  std::atomic<bool> used{false};
  char path[512] = {};
};
std::array<RemovalSlot, kSlots> g_removals;

extern "C" void stop_children_and_end(int sig) {
  for (auto& group : g_groups)
    if (const pid_t g = group.load(); g > 0) kill(-g, SIGKILL);
  for (std::size_t i = kSlots; i-- > 0;)  // files before the folder registered ahead of them
    if (g_removals[i].used.load() && unlink(g_removals[i].path) != 0) rmdir(g_removals[i].path);
  signal(sig, SIG_DFL);
  raise(sig);
}

/// Terminating signals blocked on this thread for its lifetime: a child is registered before a
/// handler can run.
class SignalsBlocked {
 public:
  SignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    for (int s : kTerminatingSignals) sigaddset(&set, s);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalsBlocked() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalsBlocked(const SignalsBlocked&) = delete;
  SignalsBlocked& operator=(const SignalsBlocked&) = delete;

 private:
  sigset_t old_;
};

}  // namespace

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string folders = path ? path : "";
  for (std::size_t at = 0; at <= folders.size();) {
    const std::size_t end = std::min(folders.find(':', at), folders.size());
    const std::string folder = end > at ? folders.substr(at, end - at) : ".";
    if (access((folder + "/" + program).c_str(), X_OK) == 0) return true;
    at = end + 1;
  }
  return false;
}

void stop_children_on_signals() {
  struct sigaction action {};
  action.sa_handler = stop_children_and_end;
  sigemptyset(&action.sa_mask);
  for (int s : kTerminatingSignals) sigaction(s, &action, nullptr);
}

void remove_on_signal(const std::string& path) {
  for (auto& slot : g_removals)
    if (!slot.used.load() && path.size() < sizeof slot.path) {
      std::memcpy(slot.path, path.c_str(), path.size() + 1);
      slot.used.store(true);
      return;
    }
}

void unregister_removal(const std::string& path) {
  for (auto& slot : g_removals)
    if (slot.used.load() && path == slot.path) slot.used.store(false);
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_path,
                           const std::string& stderr_path, const std::string& folder) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  const int out_flags = O_WRONLY | O_CREAT | O_TRUNC;
  posix_spawn_file_actions_addopen(&files, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  if (!folder.empty()) posix_spawn_file_actions_addchdir_np(&files, folder.c_str());  // glibc 2.29
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, stdout_path.empty() ? "/dev/null" : stdout_path.c_str(),
                                   out_flags, 0600);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, stderr_path.empty() ? "/dev/null" : stderr_path.c_str(),
                                   out_flags, 0600);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : kTerminatingSignals) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  // Its own session: its group is stopped as one, and a terminal's signals reach only the tool.
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSID | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  int rc = 0;
  {
    const SignalsBlocked blocked;
    rc = posix_spawnp(&pid_, args[0], &files, &attr, args.data(), environ);
    if (rc == 0)
      for (auto& group : g_groups)
        if (pid_t free = 0; group.compare_exchange_strong(free, pid_)) break;
  }
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    pid_ = -1;
    throw SpawnError("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
}

void ChildProcess::forget() noexcept {
  for (auto& group : g_groups)
    if (pid_t mine = pid_; group.compare_exchange_strong(mine, 0)) break;
}

namespace {

/// The exit code, or 128 + the signal that ended it (as a shell reports it).
int exit_code(const siginfo_t& info) noexcept {
  return info.si_code == CLD_EXITED ? info.si_status : 128 + info.si_status;
}

}  // namespace

// WNOWAIT: an ended child stays a zombie until stop(), so that its pid (its group's id) cannot
// be reused by another process before the group is killed.
std::optional<int> ChildProcess::poll() noexcept {
  if (!status_ && pid_ > 0) {
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid_)
      status_ = exit_code(info);
  }
  return status_;
}

int ChildProcess::wait() noexcept {
  if (!status_ && pid_ > 0) {
    siginfo_t info{};
    while (waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
    }
    status_ = exit_code(info);
  }
  return status_.value_or(0);
}

void ChildProcess::stop() noexcept {
  if (pid_ <= 0) return;
  if (!poll()) {
    kill(-pid_, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kChildStopGraceSeconds);
    while (!poll() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(-pid_, SIGKILL);  // what outlived SIGTERM, or a member that outlived its leader
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  forget();
  pid_ = -1;
}

}  // namespace nurbs_io
