#pragma once
// nurbs-stress --isolate: one case's plug-in runs in a child process (nurbs_plugin's
// isolated_child.hpp: its own process group, a bounded address space), so that a crash, an
// exit() or a call that never returns inside the plug-in fails that case and the sweep goes on.
// The child sends its failures and figures back through a pipe as JSON.

#include <functional>
#include <string>
#include <vector>

#include "stress.hpp"

namespace nurbs_stress {

/// What a plug-in's case found.
struct CaseOutcome {
  std::vector<Failure> failures;
  StressFigures figures;
};

/// Runs `check` in a child process and returns what it found; a child that dies by a signal,
/// ends before it has sent its outcome, or sends one that does not parse, is one failure of
/// `who` saying so. `check` gets the exit() report for its watch (CallWatch::Report): in the
/// child, a plug-in's exit() is sent back as the case's failure.
CaseOutcome run_case_in_child(
    const std::string& who,
    const std::function<CaseOutcome(void (*on_exit)(const void*, const char*, const char*))>& check);

}  // namespace nurbs_stress
