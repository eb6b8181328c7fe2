// SIGINT and SIGTERM during `pgolog run`: recorded, not fatal, so that the
// run can end cleanly (its `end` event, the environment stopped) and exit
// with 128 + the signal's number. Also names signals for messages.
#pragma once
#include <string>

namespace pg::support {

// Installs the handlers (idempotent). Until then the signals keep their
// default action.
void install_interrupt_handlers();
// The first SIGINT/SIGTERM received since the handlers were installed, or 0.
int interrupt_signal();
// A descriptor that becomes readable once a signal was recorded (for poll),
// or -1 before install_interrupt_handlers().
int interrupt_fd();
// "signal 9 (SIGKILL)".
std::string signal_text(int sig);

}  // namespace pg::support
