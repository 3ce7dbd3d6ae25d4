#include "nurbs_plugin/host.hpp"
#include "nurbs_plugin/call_watch.hpp"
#include "nurbs_plugin/elf_check.hpp"
#include "nurbs_plugin/isolated_child.hpp"

#include <errno.h>  // program_invocation_short_name: the tool a load's exit() report names
#include <poll.h>
#include <signal.h>

#include <dlfcn.h>
#include <fcntl.h>
#include <openssl/evp.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <mutex>
#include <utility>

#include "nurbs/variants.hpp"
#include "nurbs_verify/gates.hpp"

namespace nurbs_plugin {
namespace {

/// The working directory as it was, back after the plug-in's code ran: its chdir() would move
/// every relative output the tool writes after it (Cli.PluginChdirKeepsTheToolsOutputs).
class WorkingDirectoryKept {
 public:
  WorkingDirectoryKept() : fd_(::open(".", O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {}
  ~WorkingDirectoryKept() {
    if (fd_ < 0) return;
    [[maybe_unused]] const int ignored = ::fchdir(fd_);
    ::close(fd_);
  }
  WorkingDirectoryKept(const WorkingDirectoryKept&) = delete;
  WorkingDirectoryKept& operator=(const WorkingDirectoryKept&) = delete;

 private:
  int fd_;
};

/// The file's SHA-256 (OpenSSL's EVP), lower-case hex: what a report names the plug-in by.
std::string sha256_of(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw PluginError(path + ": cannot read the plug-in: " + std::strerror(errno));
  // A FIFO would block the digest for ever, a device never end it: neither is a library.
  if (!S_ISREG(st.st_mode)) throw PluginError(path + ": the plug-in is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PluginError(path + ": cannot read the plug-in: " + std::strerror(errno));
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) EVP_DigestUpdate(ctx, buf, static_cast<std::size_t>(in.gcount()));
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  EVP_DigestFinal_ex(ctx, digest, &size);
  EVP_MD_CTX_free(ctx);
  std::string hex;
  char byte[3];
  for (unsigned int i = 0; i < size; ++i) std::snprintf(byte, sizeof byte, "%02x", digest[i]), hex += byte;
  return hex;
}

std::string format(const char* fmt, double a = 0, double b = 0, double c = 0, double d = 0) {
  char line[256];
  std::snprintf(line, sizeof line, fmt, a, b, c, d);
  return line;
}

/// Most periods a run may take (gates::kPluginPeriodCapFactor x the estimate, within --max-periods).
std::size_t period_cap(const nurbs_io::LoadedCurve& c, const PluginRunSettings& run) {
  const double length = nurbs_io::control_polygon_length(c.data.control_points);
  const double cap =
      nurbs_verify::gates::kPluginPeriodCapFactor * length / (run.settings.feed_mm_s * run.settings.period_s) +
      nurbs_verify::gates::kPluginPeriodCapMargin;
  return cap < static_cast<double>(run.max_periods) ? static_cast<std::size_t>(cap) : run.max_periods;
}

/// Why a run that has made `k` periods since `started` must stop, or "": past its time limit,
/// or (once it has run kPluginRunEstimateAfterS) at a pace that needs longer for the `estimate`
/// periods (PluginRunsOverTheirTimeAreStoppedWithTheEstimate).
std::string run_time_fault(std::chrono::steady_clock::time_point started, std::size_t k, double estimate,
                           double limit_s) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (elapsed > limit_s)
    return "the run did not end within " + format("%g s (--plugin-run-limit): ", limit_s) + std::to_string(k) +
           " periods in " + format("%.3g s,", elapsed);
  if (elapsed < nurbs_verify::gates::kPluginRunEstimateAfterS || k == 0 || static_cast<double>(k) >= estimate)
    return "";
  const double pace = elapsed / static_cast<double>(k), projected = pace * estimate;
  if (projected <= limit_s) return "";
  return format("at %.3g ms a period, the %.0f periods L / (V T) estimates would take about ", pace * 1e3, estimate) +
         format("%.0f s, over --plugin-run-limit %g s: stopped after ", projected, limit_s) + std::to_string(k) +
         " periods";
}

/// Where a run's outcome goes as it happens: the tool's own PluginRun, or an --isolate child's
/// pipe to its parent.
class RunSink {
 public:
  virtual ~RunSink() = default;
  virtual void period(const nurbs::Period<double>& p) = 0;
  virtual void fault(const std::string& what) = 0;
  virtual void message(std::size_t period, const std::string& text) = 0;
  virtual void allocated(std::size_t step_allocations) = 0;  ///< once, after the last step
};

/// A period's message kept (the first gates::kPluginKeptMessages) and counted.
void note_message(PluginRun& run, std::size_t period, std::string text) {
  if (run.message_count++ < nurbs_verify::gates::kPluginKeptMessages)
    run.messages.emplace_back(period, std::move(text));
}

/// The periods of a created instance, each checked: step() succeeding, finite values, u
/// continuing from the previous period and not going back or beyond the domain, the end within
/// the cap; each good period, the first broken rule and every message go to `sink`. Returns the
/// heap allocations of the step() calls (0 when cfg.allocations is null); `periods` counts the
/// step() calls.
std::size_t drive_steps(PluginInstance& instance, const char* who, const nurbs_io::LoadedCurve& c,
                        const PluginRunSettings& cfg, CallWatch& watch, RunSink& sink, std::size_t& periods) {
  const double u_begin = c.curve.u_begin(), u_end = c.curve.u_end();
  const std::size_t cap = period_cap(c, cfg);
  const double estimate = nurbs_io::control_polygon_length(c.data.control_points) /
                          (cfg.settings.feed_mm_s * cfg.settings.period_s);  // periods, L / (V T)
  const auto started = std::chrono::steady_clock::now();
  std::size_t allocations = 0;
  double u = u_begin;
  for (std::size_t k = 0;; ++k) {
    periods = k;
    if (k >= cap) {
      sink.fault("did not finish within " + std::to_string(cap) + " periods (" +
                 format("%g x the control polygon's length / (V T), at u = %.17g of %.17g)",
                        nurbs_verify::gates::kPluginPeriodCapFactor, u, u_end));
      break;
    }
    if (const std::string slow = run_time_fault(started, k, estimate, cfg.run_time_limit_s); !slow.empty()) {
      sink.fault(slow + format(" at u = %.17g of %.17g", u, u_end));
      break;
    }
    nurbs_plugin_period p{};
    const std::size_t before = cfg.allocations ? cfg.allocations() : 0;
    watch.begin(who, "step()", k);
    const int rc = instance.step(p);
    watch.end();
    periods = k + 1;
    if (cfg.allocations) allocations += cfg.allocations() - before;
    const std::string said = plugin_text(p.message, sizeof p.message);
    if (rc != 0) {
      sink.fault("period " + std::to_string(k) + ": step() returned " + std::to_string(rc) +
                 (said.empty() ? "" : ": " + said));
      break;
    }
    if (!said.empty()) sink.message(k, said);
    const std::string at = "period " + std::to_string(k) + ": ";
    if (!(std::isfinite(p.u_start) && std::isfinite(p.u_end) && std::isfinite(p.position[0]) &&
          std::isfinite(p.position[1]) && std::isfinite(p.position[2]) && std::isfinite(p.feed_mm_s))) {
      sink.fault(at + format("non-finite value (u %g -> %g, feed %g mm/s)", p.u_start, p.u_end, p.feed_mm_s) +
                 format(", position %g %g %g mm", p.position[0], p.position[1], p.position[2]));
      break;
    }
    if (p.status == NURBS_PLUGIN_FINISHED) break;
    if (p.status != NURBS_PLUGIN_FULL && p.status != NURBS_PLUGIN_LAST) {
      sink.fault(at + "status " + std::to_string(p.status) + " is none of FULL, LAST, FINISHED");
      break;
    }
    if (p.u_start != u || p.u_end < p.u_start) {
      sink.fault(at + format("u goes from %.17g to %.17g (the previous period ended at %.17g)", p.u_start, p.u_end, u));
      break;
    }
    if (p.u_end > u_end) {
      sink.fault(at + format("u = %.17g is beyond the curve's end %.17g", p.u_end, u_end));
      break;
    }
    u = p.u_end;
    sink.period({p.u_start,
                 p.u_end,
                 {p.position[0], p.position[1], p.position[2]},
                 p.feed_mm_s,
                 p.status == NURBS_PLUGIN_LAST ? nurbs::StepStatus::kLast : nurbs::StepStatus::kFull,
                 p.flags});
    if (p.status == NURBS_PLUGIN_LAST) break;
  }
  return allocations;
}

/// Runs the plug-in: create(), its periods (drive_steps), destroy(), each call watched.
/// Throws PluginError when create() refuses.
void drive(const Plugin& plugin, const nurbs_io::LoadedCurve& c, const char* who, const PluginRunSettings& cfg,
           CallWatch& watch, RunSink& sink) {
  std::optional<PluginInstance> instance;
  watch.begin(who, "create()", CallWatch::kNoPeriod);
  try {
    instance.emplace(plugin, c.data, cfg.settings);
  } catch (...) {
    watch.end();
    throw;
  }
  watch.end();
  std::size_t periods = 0;
  sink.allocated(drive_steps(*instance, who, c, cfg, watch, sink, periods));
  watch.begin_after(who, "destroy()", periods);
  instance.reset();
  watch.end();
}

// --- isolation: the plug-in in a child process, its periods through a pipe.
// P a period, F a fault, M a period's message, A the steps' allocations, E create() refusing,
// D the run done (a child that ends without D or F ended inside the plug-in); L a probing
// child's facts of the library it loaded (Plugin::probe_in_child).
enum Record : char {
  kPeriod = 'P',
  kFault = 'F',
  kMessage = 'M',
  kAllocations = 'A',
  kRefused = 'E',
  kDone = 'D',
  kLoaded = 'L'
};

bool write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n) {
    const ssize_t w = ::write(fd, p, n);
    if (w <= 0) return false;
    p += w, n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool read_all(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n) {
    const ssize_t r = ::read(fd, p, n);
    if (r <= 0) return false;
    p += r, n -= static_cast<std::size_t>(r);
  }
  return true;
}

/// A text as its length (32 bits) and bytes.
bool write_sized(int fd, const char* text, std::size_t size) {
  const auto n = static_cast<std::uint32_t>(size);
  return write_all(fd, &n, sizeof n) && write_all(fd, text, n);
}

bool write_text(int fd, Record kind, const char* text, std::size_t size) {
  return write_all(fd, &kind, 1) && write_sized(fd, text, size);
}

/// A text write_sized wrote, at most 64 KiB: false for a longer one or a broken pipe.
bool read_sized(int fd, std::string& out) {
  std::uint32_t n = 0;
  if (!read_all(fd, &n, sizeof n) || n > (1u << 16)) return false;
  out.assign(n, '\0');
  return read_all(fd, out.data(), n);
}

/// The child's watch report: the line as its fault, to the parent (the pipe's fd is the context).
[[noreturn]] void report_to_parent(const void* fd, const char* /*who: the parent names the run*/, const char* line) {
  const std::string text = line + std::string(" (--isolate: its process ended)");
  write_text(*static_cast<const int*>(fd), kFault, text.data(), text.size());
  _exit(1);
}

/// The child's sink: each record down the pipe (a write that fails ends the child).
class PipeSink final : public RunSink {
 public:
  PipeSink(int fd, bool counts_allocations) : fd_(fd), counts_(counts_allocations) {}
  void period(const nurbs::Period<double>& p) override {
    const char kind = kPeriod;
    if (!write_all(fd_, &kind, 1) || !write_all(fd_, &p, sizeof p)) _exit(3);
  }
  void fault(const std::string& f) override { write_text(fd_, kFault, f.data(), f.size()); }
  void message(std::size_t period, const std::string& text) override {
    const char kind = kMessage;
    if (!write_all(fd_, &kind, 1) || !write_all(fd_, &period, sizeof period) ||
        !write_sized(fd_, text.data(), text.size()))
      _exit(3);
  }
  void allocated(std::size_t n) override {
    const char kind = kAllocations;
    if (counts_ && (!write_all(fd_, &kind, 1) || !write_all(fd_, &n, sizeof n))) _exit(3);
  }

 private:
  int fd_;
  bool counts_;
};

[[noreturn]] void child(int fd, const Plugin& parents, const nurbs_io::LoadedCurve& c, const PluginRunSettings& cfg) {
  try {
    std::optional<Plugin> own;  // the parent's was loaded in a child of its own (Loading::kInChildren)
    const Plugin& plugin = parents.loaded_here() ? parents : own.emplace(parents.path(), parents.selector());
    static int s_fd = fd;  // the exit() report's context, alive as long as the process
    PipeSink sink(fd, cfg.allocations != nullptr);
    const std::optional<std::string> hang =
        run_watched(cfg.call_time_limit_s, &report_to_parent, &s_fd,
                    [&](CallWatch& watch) { drive(plugin, c, plugin.name().c_str(), cfg, watch, sink); });
    if (hang) {
      const std::string line = *hang + " (--isolate: its process was ended)";
      write_text(fd, kFault, line.data(), line.size());
      _exit(1);  // the call's thread cannot be joined
    }
  } catch (const PluginError& e) {
    write_text(fd, kRefused, e.what(), std::strlen(e.what()));
  }
  std::fflush(stdout);  // what the plug-in printed, to the tool's capture (_exit flushes nothing)
  const char done = kDone;
  write_all(fd, &done, 1);
  _exit(0);
}

/// Waits for the child's next record at most `timeout_s`: false when none came in time.
bool readable_within(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  for (;;) {
    const int r = ::poll(&p, 1, static_cast<int>(timeout_s * 1000));
    if (r >= 0) return r > 0;
    if (errno != EINTR) return true;  // let the read report it
  }
}

/// Waits for the child's next record at most `timeout_s`, counting what it prints meanwhile
/// (its stdout, `prints`; -1 once it ended): false when no record came in time.
bool record_within(int fd, int& prints, Printed& printed, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    pollfd p[2] = {{fd, POLLIN, 0}, {prints, POLLIN, 0}};
    const auto left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    const int r = ::poll(p, prints >= 0 ? 2 : 1, static_cast<int>(std::max(0.0, left) * 1000));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 || p[0].revents) return true;  // a record, or an end the read reports
    if (r == 0) return false;
    char buf[4096];
    const ssize_t n = ::read(prints, buf, sizeof buf);
    if (n > 0) {
      printed.add(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      ::close(prints);
      prints = -1;
    }
  }
}

/// What the parent read of its --isolate child besides the run: whether it said it was done, was
/// stopped by the backstop, refused in create(), and how many periods came.
struct ChildRecords {
  bool done = false, stopped = false;
  std::size_t periods = 0;
  std::optional<std::string> refused;
};

/// The child's records into `run` (its periods to cfg.on_period) until it ends, breaks the
/// protocol, or sends nothing within the backstop (then it is killed).
ChildRecords read_records(int fd, int& prints, pid_t pid, double backstop_s, const PluginRunSettings& cfg,
                          PluginRun& run) {
  ChildRecords got;
  for (char kind;;) {
    if (!record_within(fd, prints, run.printed, backstop_s)) {
      ::kill(pid, SIGKILL);
      got.stopped = true;
      return got;
    }
    if (!read_all(fd, &kind, 1)) return got;
    if (kind == kDone) {  // the last record: a process the plug-in forked may hold the pipe open
      got.done = true;
      return got;
    } else if (kind == kMessage) {
      std::size_t period = 0;
      std::string text;
      if (!read_all(fd, &period, sizeof period) || !read_sized(fd, text)) return got;
      note_message(run, period, std::move(text));
    } else if (kind == kAllocations) {
      std::size_t n = 0;
      if (!read_all(fd, &n, sizeof n)) return got;
      run.step_allocations = n;
    } else if (kind == kPeriod) {
      nurbs::Period<double> p;
      if (!read_all(fd, &p, sizeof p)) return got;
      ++got.periods;
      cfg.on_period(p);
    } else {
      std::string text;
      if (!read_sized(fd, text)) return got;
      (kind == kRefused ? got.refused : run.fault) = text;
    }
  }
}

/// How the child's end is the run's fault, if it is: stopped, a signal, a nonzero status, or an
/// end without its kDone record.
std::optional<std::string> end_fault(const ChildRecords& got, int status, double backstop_s) {
  const std::string period = " in period " + std::to_string(got.periods) + " (--isolate)";
  if (got.stopped)
    return "no call returned within " + format("%g s", backstop_s) + period + ": its process was stopped";
  if (WIFSIGNALED(status))
    return "crashed with signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")" +
           period;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return "its process exited with status " + std::to_string(WEXITSTATUS(status)) + period;
  if (!got.done) return "its process ended before the run did" + period;
  return std::nullopt;
}

PluginRun run_isolated(const Plugin& plugin, const nurbs_io::LoadedCurve& c, const PluginRunSettings& cfg) {
  int out[2];  // the child's stdout, counted here: no capture thread may be alive across the fork
  if (pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error(std::string("--isolate: pipe: ") + std::strerror(errno));
  int fds[2];
  const pid_t pid = fork_isolated_child(fds);
  if (pid == 0) {
    std::fflush(stdout);
    dup2(out[1], 1);
    close(out[0]), close(out[1]);
    child(fds[1], plugin, c, cfg);
  }
  close(out[1]);
  int prints = out[0];
  PluginRun run;
  // The child's own watch reports a call over the limit; this is the backstop for a child that
  // cannot (stopped, its watcher starved).
  const double backstop_s = cfg.call_time_limit_s + nurbs_verify::gates::kPluginIsolateBackstopS;
  const ChildRecords got = read_records(fds[0], prints, pid, backstop_s, cfg, run);
  close(fds[0]);
  const int status = end_isolated_child(pid);
  // The rest of what it printed: it has ended, so the pipe ends too, unless a process it started
  // holds it (then what came within a moment is all that is counted).
  for (int quiet = 0; prints >= 0 && quiet < 2;) quiet += !record_within(-1, prints, run.printed, 0.05);
  if (prints >= 0) close(prints);
  run.printed.finish();
  if (got.refused) throw PluginError(*got.refused);
  const std::optional<std::string> ended = end_fault(got, status, backstop_s);
  if (ended && (!run.fault || got.stopped || WIFSIGNALED(status))) run.fault = ended;
  run.ended_its_process = ended.has_value();
  return run;
}

/// Why an ABI-2 table's kind and kept limits mean nothing, or "" when they do.
std::string kind_fault(const nurbs_plugin_api& api) {
  constexpr std::uint32_t known = NURBS_PLUGIN_KEEPS_ACCEL | NURBS_PLUGIN_KEEPS_JERK | NURBS_PLUGIN_KEEPS_NORMAL_ACCEL |
                                  NURBS_PLUGIN_KEEPS_END_FEEDS;
  if (api.kind != NURBS_PLUGIN_CONSTANT_FEED && api.kind != NURBS_PLUGIN_PLANNER)
    return "kind " + std::to_string(api.kind) + " is neither NURBS_PLUGIN_CONSTANT_FEED nor NURBS_PLUGIN_PLANNER";
  if (api.keeps & ~known) return "keeps " + std::to_string(api.keeps) + " holds bits no NURBS_PLUGIN_KEEPS_* names";
  if (api.kind == NURBS_PLUGIN_CONSTANT_FEED && api.keeps != 0)
    return "a constant-feed update that keeps limits (keeps " + std::to_string(api.keeps) + "): declare it a planner";
  return "";
}

/// Why a plug-in's own name cannot name its runs and files, or "" when it can.
std::string name_fault(const char* name) {
  const std::size_t n = std::strlen(name);
  if (n == 0) return "its name is empty";
  if (n > kMaxPluginNameLength)
    return "its name of " + std::to_string(n) + " characters is longer than " + std::to_string(kMaxPluginNameLength);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c == '/' || c == '\\' || c < 0x20 || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02x", c);
      return "its name holds " +
             std::string(c == '/'    ? "'/'"
                         : c == '\\' ? "'\\'"
                                     : code) +
             " at character " + std::to_string(i + 1) + " (names become file names and table cells)";
    }
  }
  return "";
}

}  // namespace

Plugin::Plugin(const std::string& path, const std::string& name, Loading loading) : path_(path), selector_(name) {
  sha256_ = sha256_of(path);
  if (const std::string why = elf_fault(path); !why.empty()) throw PluginError(path + ": " + why);
  if (loading == Loading::kInChildren) {
    probe_in_child();
    return;
  }
  if (!in_isolated_child())
    capture_plugin_stdout();  // from its constructors on (an --isolate child's is a pipe already)
  const WorkingDirectoryKept kept;
  load_here(name, &report_and_exit, program_invocation_short_name);
}

// The child that loads an --isolate plug-in for the parent: kLoaded and its facts (ABI version,
// kind, kept limits, then its name as a text record), or kRefused and why it cannot be used.
void Plugin::probe_in_child() {
  int fds[2];
  const pid_t pid = fork_isolated_child(fds);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);  // its prints while loading are the runs' to count
    if (null >= 0) dup2(null, 1);
    try {
      static int s_fd = fds[1];  // the exit() report's context, alive as long as the process
      Plugin here;
      here.path_ = path_;
      here.load_here(selector_, &report_to_parent, &s_fd);
      const std::int32_t facts[3] = {here.abi_version(), here.kind(), static_cast<std::int32_t>(here.keeps())};
      const char kind = kLoaded;
      if (write_all(fds[1], &kind, 1) && write_all(fds[1], facts, sizeof facts))
        write_sized(fds[1], here.name().data(), here.name().size());
    } catch (const std::exception& e) {
      write_text(fds[1], kRefused, e.what(), std::strlen(e.what()));
    }
    _exit(0);
  }
  std::string why;
  char kind = 0;
  std::int32_t facts[3] = {0, 0, 0};
  const double limit_s = nurbs_verify::gates::kPluginCallTimeLimitS;
  if (!readable_within(fds[0], limit_s)) {
    ::kill(pid, SIGKILL);
    why = path_ + ": loading it did not end within " + format("%g s", limit_s) + " (--isolate)";
  } else if (read_all(fds[0], &kind, 1)) {
    if (kind == kRefused) read_sized(fds[0], why);
    if (kind == kFault && read_sized(fds[0], why)) why = path_ + ": " + why;  // its exit() while loading
    if (kind == kLoaded && read_all(fds[0], facts, sizeof facts) && readable_within(fds[0], limit_s))
      read_sized(fds[0], name_);
  }
  close(fds[0]);
  const int status = end_isolated_child(pid);
  if (why.empty() && name_.empty()) {
    why = WIFSIGNALED(status) ? "loading it crashed with signal " + std::to_string(WTERMSIG(status)) + " (" +
                                    strsignal(WTERMSIG(status)) + ")"
                              : "loading it ended its process (status " + std::to_string(WEXITSTATUS(status)) +
                                    ") before it said what it is";
    why = path_ + ": " + why + " (--isolate)";
  }
  if (!why.empty()) throw PluginError(why);
  abi_version_ = facts[0];
  kind_ = static_cast<nurbs_plugin_kind>(facts[1]);
  keeps_ = static_cast<std::uint32_t>(facts[2]);
}

void Plugin::load_here(const std::string& name, CallWatch::Report on_exit, const void* context) {
  const std::string& path = path_;
  // A path without '/' would be searched for in the library path: load the file named.
  const std::string file = path.find('/') == std::string::npos ? "./" + path : path;
  {
    const ExitGuard guard(path.c_str(), "loading it", on_exit, context);
    handle_ = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  }
  if (!handle_) throw PluginError(path + ": not a loadable plug-in: " + dlerror());
  const auto entry = reinterpret_cast<nurbs_plugin_entry_fn>(dlsym(handle_, NURBS_PLUGIN_ENTRY_SYMBOL));
  if (!entry) {  // left loaded, as every library (~Plugin): its threads may run
    throw PluginError(path + ": no symbol " NURBS_PLUGIN_ENTRY_SYMBOL
                             " (a plug-in exports it; see nurbs_interp/plugin.h)");
  }
  {
    const ExitGuard guard(path.c_str(), "its entry", on_exit, context);
    api_ = entry(name.empty() ? nullptr : name.c_str());
  }
  std::string why;
  if (!api_)
    why = name.empty() ? "it returned no interpolator" : "it has no interpolator named '" + name + "'";
  else if (api_->abi_version < NURBS_PLUGIN_ABI_OLDEST || api_->abi_version > NURBS_PLUGIN_ABI_VERSION)
    why = "ABI version " + std::to_string(api_->abi_version) + ", this suite loads " +
          std::to_string(NURBS_PLUGIN_ABI_OLDEST) + " to " + std::to_string(NURBS_PLUGIN_ABI_VERSION) +
          " (rebuild it against this nurbs_interp/plugin.h)";
  else if (!api_->name || !api_->create || !api_->step || !api_->reset || !api_->destroy)
    why = "its table lacks " + std::string(!api_->name     ? "name"
                                           : !api_->create ? "create"
                                           : !api_->step   ? "step"
                                           : !api_->reset  ? "reset"
                                                           : "destroy");
  if (why.empty()) why = name_fault(api_->name);
  if (why.empty() && api_->abi_version >= 2) why = kind_fault(*api_);
  if (!why.empty()) {
    api_ = nullptr;
    throw PluginError(path + ": " + why);
  }
  name_ = api_->name;
  abi_version_ = api_->abi_version;
  if (api_->abi_version >= 2) {  // a version-1 table ends before these
    kind_ = static_cast<nurbs_plugin_kind>(api_->kind);
    keeps_ = api_->keeps;
  }
}

PluginInstance::PluginInstance(const Plugin& plugin, const nurbs_io::CurveData& c,
                               const nurbs_plugin_settings& settings)
    : api_(plugin.loaded_here() ? &plugin.api() : nullptr), settings_(given_settings(plugin, settings)) {
  if (!api_) throw std::logic_error(plugin.path() + ": loaded in children only (Loading::kInChildren)");
  for (const auto& p : c.control_points) points_.insert(points_.end(), {p.x, p.y, p.z});
  curve_ = {c.degree, c.knots.size(), c.knots.data(), c.control_points.size(), points_.data(), c.weights.data()};
  char error[512] = "";
  self_ = api_->create(&curve_, &settings_, error, sizeof error);
  if (!self_) {
    const std::string why = plugin_text(error, sizeof error);
    throw PluginError(plugin.path() + ": " + plugin.name() +
                      ": create() refused the run: " + (why.empty() ? "(no message)" : why));
  }
}

PluginInstance::~PluginInstance() { api_->destroy(self_); }

// Never dlclose()d: a call left running or a thread of the library's own may still run its code
// (Cli.APluginsPrintsOutsideItsCallsStayOutOfTheToolsOutput); the process's end unloads it.
Plugin::~Plugin() = default;

nurbs_plugin_settings given_settings(const Plugin& plugin, const nurbs_plugin_settings& s) {
  nurbs_plugin_settings out = s;
  if (plugin.abi_version() < 2) {  // version 1 had the run's A and J, and no later field
    out.max_normal_accel_mm_s2 = out.start_feed_mm_s = out.end_feed_mm_s = 0;
    return out;
  }
  const std::uint32_t keeps = plugin.keeps();
  if (!(keeps & NURBS_PLUGIN_KEEPS_ACCEL)) out.max_accel_mm_s2 = 0;
  if (!(keeps & NURBS_PLUGIN_KEEPS_JERK)) out.max_jerk_mm_s3 = 0;
  if (!(keeps & NURBS_PLUGIN_KEEPS_NORMAL_ACCEL)) out.max_normal_accel_mm_s2 = 0;
  if (!(keeps & NURBS_PLUGIN_KEEPS_END_FEEDS)) out.start_feed_mm_s = out.end_feed_mm_s = 0;
  return out;
}

std::string plugin_text(const char* text, std::size_t size) {
  std::string out(text, strnlen(text, size));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return out;
}

PluginSpec parse_plugin_spec(const std::string& spec) {
  const std::size_t colon = spec.rfind(':');
  if (colon != std::string::npos && spec.find('/', colon) == std::string::npos && colon >= 3 &&
      spec.compare(colon - 3, 3, ".so") == 0)
    return {spec.substr(0, colon), spec.substr(colon + 1)};
  return {spec, std::string()};
}

std::shared_ptr<const Plugin> load_plugin(const std::string& spec, Loading loading) {
  const PluginSpec parsed = parse_plugin_spec(spec);
  return std::make_shared<const Plugin>(parsed.path, parsed.name, loading);  // its messages name the path
}

std::vector<std::string> built_in_source_names() {
  std::vector<std::string> out{"batched", "recorded", nurbs::variant_name(nurbs::Variant::kLookahead)};
  for (nurbs::Variant v : nurbs::kAllVariants) out.emplace_back(nurbs::variant_name(v));
  return out;
}

void refuse_shared_names(const std::vector<std::shared_ptr<const Plugin>>& plugins) {
  const std::vector<std::string> built_in = built_in_source_names();
  for (std::size_t i = 0; i < plugins.size(); ++i) {
    const Plugin& p = *plugins[i];
    for (const auto& name : built_in)
      if (p.name() == name)
        throw PluginError(p.path() + ": its interpolator calls itself '" + name +
                          "', the name of a built-in one: its results could not be told apart");
    for (std::size_t j = 0; j < i; ++j)
      if (plugins[j]->name() == p.name())
        throw PluginError(p.path() + " and " + plugins[j]->path() + ": both interpolators call themselves '" +
                          p.name() + "': their results could not be told apart");
  }
}

/// The tool's sink: a PluginRun shared with the run's thread, which a caller that left it (a call
/// that never returned) no longer reads.
class SharedSink final : public RunSink {
 public:
  SharedSink(bool counts_allocations, std::function<void(const nurbs::Period<double>&)> on_period)
      : counts_(counts_allocations), on_period_(std::move(on_period)) {}
  void period(const nurbs::Period<double>& p) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!left_) on_period_(p);
  }
  void fault(const std::string& f) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!left_) run_.fault = f;
  }
  void message(std::size_t period, const std::string& text) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!left_) note_message(run_, period, text);
  }
  void allocated(std::size_t n) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!left_ && counts_) run_.step_allocations = n;
  }
  /// The run so far; the sink takes nothing more.
  PluginRun leave() {
    std::lock_guard<std::mutex> lock(mutex_);
    left_ = true;
    return std::move(run_);
  }

 private:
  bool counts_;
  std::function<void(const nurbs::Period<double>&)> on_period_;
  std::mutex mutex_;
  bool left_ = false;
  PluginRun run_;
};

PluginRun run_plugin(const Plugin& plugin, const nurbs_io::LoadedCurve& curve, const PluginRunSettings& settings,
                     bool isolated) {
  if (isolated) return run_isolated(plugin, curve, settings);
  // What the run's thread touches, owned by it: a call left running outlives this frame.
  struct Shared {
    Shared(const nurbs_io::LoadedCurve& c, std::string name, const PluginRunSettings& s)
        : curve(c), who(std::move(name)), sink(s.allocations != nullptr, s.on_period) {}
    nurbs_io::LoadedCurve curve;
    std::string who;
    SharedSink sink;
  };
  auto shared = std::make_shared<Shared>(curve, plugin.name(), settings);
  const WorkingDirectoryKept kept;
  PrintsDuring prints;  // what it prints while it runs is the run's
  const std::optional<std::string> hang =
      run_watched(settings.call_time_limit_s, &report_and_exit, settings.tool,
                  [shared, loaded = &plugin, settings](CallWatch& watch) {
                    drive(*loaded, shared->curve, shared->who.c_str(), settings, watch, shared->sink);
                  });
  PluginRun run = shared->sink.leave();
  run.printed = prints.close();
  if (hang) run.fault = *hang;
  return run;
}

}  // namespace nurbs_plugin
