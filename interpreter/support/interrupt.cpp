#include "support/interrupt.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>

namespace pg::support {

namespace {

std::atomic<int> g_signal{0};
int g_pipe[2] = {-1, -1};

extern "C" void on_interrupt(int sig) {
  int expected = 0;
  g_signal.compare_exchange_strong(expected, sig);
  if (g_pipe[1] >= 0) {
    char c = 1;
    ssize_t w = write(g_pipe[1], &c, 1);  // async-signal-safe; a full pipe is already readable
    (void)w;
  }
}

}  // namespace

void install_interrupt_handlers() {
  if (g_pipe[0] >= 0) return;
  if (pipe(g_pipe) != 0) {
    g_pipe[0] = g_pipe[1] = -1;
  } else {
    for (int fd : g_pipe) {
      fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
      fcntl(fd, F_SETFD, FD_CLOEXEC);
    }
  }
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupt_signal() { return g_signal.load(); }

int interrupt_fd() { return g_pipe[0]; }

std::string signal_text(int sig) {
  std::string out = "signal " + std::to_string(sig);
  if (const char* abbrev = sigabbrev_np(sig)) out += std::string(" (SIG") + abbrev + ")";
  return out;
}

}  // namespace pg::support
