#pragma once
// An --isolate child process: forked with a pipe to its parent, in a process group of its own
// and a bounded address space, and ended with everything it left in that group. nurbs-verify's
// plug-in runs (host.cpp) and nurbs-stress's cases (isolated_case.cpp) run in one.

#include <sys/types.h>

namespace nurbs_plugin {

/// Forks a child with a pipe to its parent (fds[1] in the child, fds[0] in the parent): 0 in the
/// child, whose address space is gates::kPluginIsolateAddressSpaceBytes (not under
/// AddressSanitizer, whose shadow memory alone is larger), the child's pid in the parent.
/// Throws std::runtime_error when no pipe or process can be made.
pid_t fork_isolated_child(int fds[2]);

/// Whether this process is such a child.
bool in_isolated_child() noexcept;

/// Reaps the child and ends every process it left in its group (a plug-in that forked): its
/// wait status.
int end_isolated_child(pid_t pid);

}  // namespace nurbs_plugin
