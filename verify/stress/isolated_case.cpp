#include "isolated_case.hpp"

#include <signal.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "nurbs_plugin/isolated_child.hpp"

namespace nurbs_stress {
namespace {

/// Most bytes a child's outcome may take (its failures are lines, its figures a few numbers).
constexpr std::size_t kMaxOutcomeBytes = 1 << 24;

int g_outcome_fd = -1;  ///< in the child: the pipe to the parent

nlohmann::json worst_to_json(const Worst& w) { return {w.value, w.case_index, w.variant}; }
Worst worst_from_json(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<std::uint64_t>(), j.at(2).get<std::string>()};
}

std::string outcome_text(const CaseOutcome& o) {
  nlohmann::json failures = nlohmann::json::array(), allocations = nlohmann::json::object();
  for (const auto& f : o.failures) failures.push_back({f.variant, f.what});
  for (const auto& [name, a] : o.figures.plugin_allocations)
    allocations[name] = {a.runs, a.runs_allocating, a.allocations, a.periods, worst_to_json(a.per_period)};
  const StressFigures& f = o.figures;
  return nlohmann::json{{"failures", failures},
                        {"runs", f.runs},
                        {"periods", f.periods},
                        {"arc", worst_to_json(f.arc_per_feed_period)},
                        {"stall", worst_to_json(f.periods_per_stall_bound)},
                        {"allocations", allocations}}
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

CaseOutcome outcome_from(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  CaseOutcome o;
  for (const auto& f : j.at("failures")) o.failures.push_back({f.at(0).get<std::string>(), f.at(1).get<std::string>()});
  o.figures.runs = j.at("runs").get<std::uint64_t>();
  o.figures.periods = j.at("periods").get<std::uint64_t>();
  o.figures.arc_per_feed_period = worst_from_json(j.at("arc"));
  o.figures.periods_per_stall_bound = worst_from_json(j.at("stall"));
  for (const auto& [name, a] : j.at("allocations").items())
    o.figures.plugin_allocations[name] = {a.at(0).get<std::uint64_t>(), a.at(1).get<std::uint64_t>(),
                                          a.at(2).get<std::uint64_t>(), a.at(3).get<std::uint64_t>(),
                                          worst_from_json(a.at(4))};
  return o;
}

void write_all(int fd, const std::string& text) {
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

/// In the child: a plug-in's exit() inside its call, sent as the case's one failure.
[[noreturn]] void send_exit(const void*, const char* who, const char* line) {
  CaseOutcome o;
  o.failures.push_back({who, line});
  write_all(g_outcome_fd, outcome_text(o));
  _exit(0);
}

}  // namespace

CaseOutcome run_case_in_child(
    const std::string& who, const std::function<CaseOutcome(void (*)(const void*, const char*, const char*))>& check) {
  int fds[2];
  pid_t pid = 0;
  try {
    pid = nurbs_plugin::fork_isolated_child(fds);
  } catch (const std::runtime_error& e) {
    return {{{who, e.what()}}, {}};
  }
  if (pid == 0) {  // the child: a fault is its own, seen by the parent as the signal it is
    g_outcome_fd = fds[1];
    for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) signal(s, SIG_DFL);
    std::string text;
    try {
      text = outcome_text(check(&send_exit));
    } catch (const std::exception& e) {
      text = outcome_text({{{who, std::string("its case threw: ") + e.what()}}, {}});
    }
    write_all(fds[1], text);
    _exit(0);
  }
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    if (text.size() < kMaxOutcomeBytes) text.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  const int status = nurbs_plugin::end_isolated_child(pid);
  if (WIFSIGNALED(status))
    return {{{who, std::string("crashed with SIG") + sigabbrev_np(WTERMSIG(status)) +
                       " (--isolate: in its child process; the sweep goes on)"}},
            {}};
  if (text.empty())
    return {{{who, "ended its child process (exit code " + std::to_string(WEXITSTATUS(status)) +
                       ") before its case did (--isolate)"}},
            {}};
  try {
    return outcome_from(text);
  } catch (const nlohmann::json::exception& e) {
    return {{{who, std::string("--isolate: its child's outcome does not parse: ") + e.what()}}, {}};
  }
}

}  // namespace nurbs_stress
