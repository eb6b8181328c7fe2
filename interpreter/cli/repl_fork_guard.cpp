#include "cli/repl_fork_guard.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <iostream>

namespace pg::cli::repl {

namespace {

void flush_all() {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
}

}  // namespace

bool guarded(bool interactive, const std::function<bool()>& f) {
  if (!interactive) return f();
  flush_all();
  pid_t pid = fork();
  if (pid < 0) return f();
  if (pid == 0) {
    std::signal(SIGINT, SIG_DFL);
    bool ok = false;
    try {
      ok = f();
    } catch (...) {
      ok = false;
    }
    flush_all();
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  pid_t r;
  while ((r = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  if (r < 0) return false;
  if (WIFSIGNALED(status)) {
    if (WTERMSIG(status) == SIGINT)
      std::cout << "\ninterrupted\n";
    else
      std::cerr << "pgolog: error: the command ended with signal " << WTERMSIG(status) << "\n";
    std::cout.flush();
    return false;
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace pg::cli::repl
