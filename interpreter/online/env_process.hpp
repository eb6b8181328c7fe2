// The external environment of `pgolog run --env`: a child process started
// as `/bin/sh -c COMMAND` in its own process group, spoken to over pipes.
// Reading is linear with a maximum line length (line_buffer.hpp) and holds
// at most about one such line; writing never drops a message (it waits for
// the environment to read, or fails);
// every wait ends early on SIGINT/SIGTERM (support/interrupt.hpp).
#pragma once
#include <sys/types.h>

#include <optional>
#include <string>

#include "online/line_buffer.hpp"

namespace pg::online {

class EnvProcess {
 public:
  enum class Io { Ok, Timeout, Eof, TooLong, Interrupted, Closed };

  EnvProcess() = default;
  EnvProcess(const EnvProcess&) = delete;
  EnvProcess& operator=(const EnvProcess&) = delete;
  ~EnvProcess() { stop(false); }

  // Starts `sh -c cmd`. False (err set) when that fails.
  bool start(const std::string& cmd, std::string& err);
  // Writes `line` and a newline, waiting while the pipe is full (reading what
  // the environment writes meanwhile, so that neither side deadlocks).
  // timeout_ms < 0: no limit. Closed: the environment no longer reads its input.
  Io send(const std::string& line, int timeout_ms);
  // Reads one line. timeout_ms < 0 waits without limit. Eof: the
  // environment closed its output (or was stopped). TooLong: `line` holds
  // its first 256 bytes.
  Io read_line(std::string& line, int timeout_ms);
  // How the command ended, if it has within wait_ms: "exited with status 3",
  // "was killed by signal 9 (SIGKILL)"; nullopt while it runs. `failed` is
  // set unless it exited with status 0.
  std::optional<std::string> ended(int wait_ms, bool& failed, int& exit_code);
  // Bytes read from the environment and not yet taken as lines: at most a
  // maximum line (1 MiB) and one read (64 KiB), whatever it writes.
  size_t buffered() const { return buf_.pending(); }
  // Ends the environment: closes its input; unless `at_once`, gives it half
  // a second to end by itself; then SIGTERM to its process group, and
  // SIGKILL after a second's grace. Idempotent.
  void stop(bool at_once);

 private:
  bool alive();
  bool wait_gone(int ms);
  // Reads what is available into buf_ (false: end of its output).
  bool fill();

  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
  LineBuffer buf_;
  bool eof_ = false;
  bool reaped_ = false;
  int status_ = 0;
};

}  // namespace pg::online
