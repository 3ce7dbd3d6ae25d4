#pragma once
// nurbs-verify --recorded: a controller's recorded position stream measured against the
// program it was to follow (recorded.hpp). Same exit codes as every run: 0 pass, 1 a coverage
// check or a --max-* gate failed, 2 bad input.

namespace nurbs_verify {

/// Whether the command line asks for a recorded run (it names --recorded).
bool is_recorded_call(int argc, char** argv);

/// Parses, measures and writes a recorded run; returns the exit code.
int recorded_main(int argc, char** argv);

}  // namespace nurbs_verify
