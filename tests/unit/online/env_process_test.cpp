// EnvProcess (online/env_process.hpp): the child of `pgolog run --env`,
// started as `/bin/sh -c COMMAND`, spoken to over pipes. The children are
// `cat`, `printf`, `sleep` and small `sh` scripts whose output is known by
// reading them; signal numbers are Linux's (signal(7): SIGKILL 9, SIGTERM 15).
// Time limits are wide: they tell "ended" from "hung", nothing finer.
#include <catch2/catch.hpp>

#include <chrono>
#include <string>

#include "online/env_process.hpp"

using pg::online::EnvProcess;
using Io = EnvProcess::Io;
using Clock = std::chrono::steady_clock;

namespace {

void start(EnvProcess& p, const std::string& cmd) {
  std::string err;
  REQUIRE(p.start(cmd, err));
  CHECK(err.empty());
}

// How the child ended, waiting up to 10 s; "running" if it has not.
std::string end_text(EnvProcess& p, bool& failed, int& code) {
  failed = false;
  code = -2;
  auto e = p.ended(10000, failed, code);
  return e ? *e : "running";
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

TEST_CASE("env process: cat echoes what is sent, and exits 0 once its input closes", "[online]") {
  EnvProcess p;
  start(p, "cat");
  CHECK(p.send("{\"type\":\"time\",\"t\":1}", 5000) == Io::Ok);
  CHECK(p.send("second", 5000) == Io::Ok);
  std::string line;
  REQUIRE(p.read_line(line, 5000) == Io::Ok);
  CHECK(line == "{\"type\":\"time\",\"t\":1}");
  REQUIRE(p.read_line(line, 5000) == Io::Ok);
  CHECK(line == "second");
  bool failed = true;
  int code = -2;
  CHECK_FALSE(p.ended(0, failed, code));  // still running: cat waits for input
  p.stop(false);                          // closes its input: cat ends by itself
  CHECK(end_text(p, failed, code) == "exited with status 0");
  CHECK_FALSE(failed);
  CHECK(code == 0);
  p.stop(false);  // idempotent
}

TEST_CASE("env process: lines, a last line without newline, then end of output", "[online]") {
  EnvProcess p;
  start(p, "printf 'a\\n\\nb\\r\\nlast'");
  std::string line;
  // "a\n\nb\r\nlast": "a", "", "b\r" (the \r is kept), and "last" at the end
  REQUIRE(p.read_line(line, 5000) == Io::Ok);
  CHECK(line == "a");
  REQUIRE(p.read_line(line, 5000) == Io::Ok);
  CHECK(line == "");
  REQUIRE(p.read_line(line, 5000) == Io::Ok);
  CHECK(line == "b\r");
  REQUIRE(p.read_line(line, 5000) == Io::Ok);
  CHECK(line == "last");
  CHECK(p.read_line(line, 5000) == Io::Eof);
  CHECK(p.read_line(line, 5000) == Io::Eof);  // and stays there
}

TEST_CASE("env process: the exit status of sh -c", "[online]") {
  EnvProcess p;
  start(p, "exit 3");
  std::string line;
  CHECK(p.read_line(line, 5000) == Io::Eof);
  bool failed = false;
  int code = -2;
  CHECK(end_text(p, failed, code) == "exited with status 3");
  CHECK(failed);
  CHECK(code == 3);
}

TEST_CASE("env process: an unknown command is sh's status 127", "[online]") {
  EnvProcess p;
  // POSIX sh: "command not found" exits 127 (sh's message goes to our stderr)
  start(p, "exec /nonexistent/pgolog-no-such-command 2>/dev/null");
  bool failed = false;
  int code = -2;
  CHECK(end_text(p, failed, code) == "exited with status 127");
  CHECK(failed);
}

TEST_CASE("env process: a child killed by a signal is named", "[online]") {
  bool failed = false;
  int code = -2;
  SECTION("SIGKILL") {
    EnvProcess p;
    start(p, "kill -9 $$");
    CHECK(end_text(p, failed, code) == "was killed by signal 9 (SIGKILL)");
    CHECK(failed);
    CHECK(code == -1);
  }
  SECTION("SIGTERM") {
    EnvProcess p;
    start(p, "kill -TERM $$");
    CHECK(end_text(p, failed, code) == "was killed by signal 15 (SIGTERM)");
    CHECK(failed);
  }
}

TEST_CASE("env process: reading times out on a silent child", "[online]") {
  EnvProcess p;
  start(p, "sleep 30");
  std::string line;
  auto t0 = Clock::now();
  CHECK(p.read_line(line, 300) == Io::Timeout);
  double secs = seconds_since(t0);
  CHECK(secs >= 0.29);
  CHECK(secs < 10);
  // stop(true): SIGTERM to its group at once; sleep dies of it
  t0 = Clock::now();
  p.stop(true);
  CHECK(seconds_since(t0) < 10);
  bool failed = false;
  int code = -2;
  CHECK(end_text(p, failed, code) == "was killed by signal 15 (SIGTERM)");
}

TEST_CASE("env process: a child that ignores TERM is killed", "[online]") {
  EnvProcess p;
  // sh ignores TERM and its input; the loop keeps it alive until KILL
  start(p, "trap '' TERM; while :; do sleep 1; done");
  bool failed = false;
  int code = -2;
  CHECK_FALSE(p.ended(200, failed, code));
  auto t0 = Clock::now();
  p.stop(false);  // 0.5 s grace, TERM (ignored by sh), 1 s grace, KILL
  double secs = seconds_since(t0);
  CHECK(secs >= 1.4);
  CHECK(secs < 10);
  CHECK(end_text(p, failed, code) == "was killed by signal 9 (SIGKILL)");
}

TEST_CASE("env process: a line over the maximum is TooLong with a short prefix", "[online]") {
  EnvProcess p;
  // 2,000,000 bytes 'x' and no newline: more than the 1 MiB (1,048,576) maximum
  start(p, "head -c 2000000 /dev/zero | tr '\\000' x; sleep 30");
  std::string line;
  CHECK(p.read_line(line, 10000) == Io::TooLong);
  CHECK(line == std::string(256, 'x'));
  p.stop(true);
}

TEST_CASE("env process: sending to a child that no longer reads", "[online]") {
  SECTION("it exited: Closed") {
    EnvProcess p;
    start(p, "exit 0");
    bool failed = true;
    int code = -2;
    REQUIRE(end_text(p, failed, code) == "exited with status 0");
    CHECK(p.send("{\"type\":\"send\"}", 1000) == Io::Closed);
  }
  SECTION("it runs but never reads: the pipe fills, the send times out, nothing is dropped silently") {
    EnvProcess p;
    start(p, "sleep 30");
    // a pipe holds 64 KiB on Linux (pipe(7)); 1 MiB cannot go through
    auto t0 = Clock::now();
    CHECK(p.send(std::string(1 << 20, 'x'), 300) == Io::Timeout);
    CHECK(seconds_since(t0) >= 0.29);
    p.stop(true);
  }
  SECTION("after stop: Closed, and reading ends at once") {
    EnvProcess p;
    start(p, "cat");
    p.stop(true);
    CHECK(p.send("x", 1000) == Io::Closed);
    std::string line;
    CHECK(p.read_line(line, -1) == Io::Eof);  // without a limit: it must not wait forever
  }
}

TEST_CASE("env process: a big send while the child writes a lot does not deadlock", "[online]") {
  EnvProcess p;
  // The child first writes 300,000 newlines (more than a 64 KiB pipe holds,
  // so it blocks until we read), then reads our 4 MiB line (4,194,304 bytes
  // and its newline) and says "done". The send only gets through if send()
  // reads the child's output while it waits.
  start(p, "head -c 300000 /dev/zero | tr '\\000' '\\n'; head -c 4194305 > /dev/null; echo done");
  CHECK(p.send(std::string(4 << 20, 'y'), 20000) == Io::Ok);
  std::string line;
  size_t blank = 0;
  Io io;
  while ((io = p.read_line(line, 10000)) == Io::Ok && line.empty()) ++blank;
  CHECK(blank == 300000u);
  REQUIRE(io == Io::Ok);
  CHECK(line == "done");
  CHECK(p.read_line(line, 10000) == Io::Eof);
}

TEST_CASE("env process: the child inherits none of our other pipes", "[online]") {
  // Two children at once: the second must not hold the first one's input
  // open, or the first `cat` would never see the end of its input and would
  // need SIGTERM instead of exiting 0 by itself.
  EnvProcess a, b;
  start(a, "cat");
  start(b, "cat");
  a.stop(false);
  bool failed = true;
  int code = -2;
  CHECK(end_text(a, failed, code) == "exited with status 0");
  b.stop(false);
  CHECK(end_text(b, failed, code) == "exited with status 0");
}

TEST_CASE("env process: what is held from a child that writes without end stays bounded", "[online]") {
  // At most a maximum line (1,048,576 bytes) and one 64 KiB read.
  const size_t bound = 1048576 + 65536;
  SECTION("an endless line: TooLong, with at most the bound held") {
    EnvProcess p;
    start(p, "yes | tr -d '\\n'");
    std::string line;
    CHECK(p.read_line(line, 10000) == Io::TooLong);
    CHECK(line == std::string(256, 'y'));
    CHECK(p.buffered() <= bound);
    p.stop(true);
  }
  SECTION("endless lines while a send waits: the send times out, at most the bound held") {
    EnvProcess p;
    // `yes` writes "y\n" as fast as it can and never reads its input
    start(p, "yes");
    CHECK(p.send(std::string(1 << 20, 'x'), 1000) == Io::Timeout);
    CHECK(p.buffered() > 0);
    CHECK(p.buffered() <= bound);
    std::string line;
    REQUIRE(p.read_line(line, 1000) == Io::Ok);
    CHECK(line == "y");
    p.stop(true);
  }
}
