// The REPL's guard around long commands (project, run, solve): on a terminal
// they run in a child process, so that Ctrl-C ends the computation and not
// the session.
#pragma once
#include <functional>

namespace pg::cli::repl {

// Runs f, in a child process when `interactive` (Ctrl-C, which reaches the
// whole foreground process group, then ends only the child). f must not
// change the session: a child's changes are lost. Returns f's result (false
// when it was interrupted or ended by a signal, which is reported).
bool guarded(bool interactive, const std::function<bool()>& f);

}  // namespace pg::cli::repl
