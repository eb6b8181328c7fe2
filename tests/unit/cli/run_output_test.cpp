// run's event printer (cli/run_output.hpp): the JSON lines of CLI.md, written
// directly for plain action events and through nlohmann otherwise, and when
// the output is flushed (at the end event, every event under --env and
// --realtime, else at most every 50 ms).
#include <catch2/catch.hpp>

#include <sstream>
#include <string>

#include "../support/test_helpers.hpp"
#include "cli/run_output.hpp"

using pg::support::Num;
using pgtest::term;
using pgtest::World;

namespace {

// A string buffer that counts how often it is flushed.
struct CountingBuf : std::stringbuf {
  int syncs = 0;
  int sync() override {
    ++syncs;
    return std::stringbuf::sync();
  }
};

pg::online::Event action_event(Num t, const char* source, const char* action) {
  pg::online::Event ev;
  ev.t = t;
  ev.source = source;
  ev.action = term(action);
  return ev;
}

const char* kDomain = "fluent(n, number).\ninitially(n, 0).\n";

}  // namespace

TEST_CASE("run printer: action events as CLI.md's JSON lines", "[cli]") {
  World w(kDomain);
  REQUIRE(w.ok());
  CountingBuf buf;
  std::ostream out(&buf);
  pg::cli::RunPrinter pr(w.d, true, false, out);
  pr.event(action_event(Num(10), "world", "reply(inspect, ok)"));
  pr.event(action_event(Num(0), "controller", "send(fork, inspect)"));
  // A quote and a backslash in a string: JSON escapes them (\" and \\).
  pr.event(action_event(Num(0), "controller", "say(\"a\\\"b\")"));
  // A time that is not an integer is a JSON number with a fraction.
  pr.event(action_event(Num::ratio(1, 2), "controller", "say(x)"));
  CHECK(buf.str() ==
        "{\"t\":10,\"source\":\"world\",\"action\":\"reply(inspect,ok)\"}\n"
        "{\"t\":0,\"source\":\"controller\",\"action\":\"send(fork,inspect)\"}\n"
        "{\"t\":0,\"source\":\"controller\",\"action\":\"say(\\\"a\\\\\\\"b\\\")\"}\n"
        "{\"t\":0.5,\"source\":\"controller\",\"action\":\"say(x)\"}\n");
}

TEST_CASE("run printer: flushed at the end event, not after every event", "[cli]") {
  World w(kDomain);
  REQUIRE(w.ok());
  CountingBuf buf;
  std::ostream out(&buf);
  pg::cli::RunPrinter pr(w.d, true, false, out);
  pr.set_flush_interval(std::chrono::hours(1));  // no flush by the clock within this test
  for (int i = 0; i < 5; ++i) pr.event(action_event(Num(i), "controller", "send(fork, inspect)"));
  CHECK(buf.syncs == 0);
  pg::online::Event end;
  end.t = Num(5);
  end.source = "end";
  end.status = "final";
  pr.event(end);
  CHECK(buf.syncs == 1);
  CHECK(buf.str().substr(buf.str().rfind('{')) == "{\"t\":5,\"event\":\"end\",\"status\":\"final\"}\n");
  // flush() (before a warning goes to stderr) flushes at once.
  pr.event(action_event(Num(6), "controller", "send(fork, inspect)"));
  pr.flush();
  CHECK(buf.syncs == 2);
  // A zero interval flushes every event (the clock has always moved on by 0 ms).
  pr.set_flush_interval(std::chrono::milliseconds(0));
  pr.event(action_event(Num(7), "controller", "send(fork, inspect)"));
  CHECK(buf.syncs == 3);
}

TEST_CASE("run printer: under --env and --realtime every event is flushed", "[cli]") {
  World w(kDomain);
  REQUIRE(w.ok());
  CountingBuf buf;
  std::ostream out(&buf);
  for (bool json : {true, false}) {
    buf.syncs = 0;
    pg::cli::RunPrinter pr(w.d, json, false, out);
    pr.set_flush_each(true);
    pr.set_flush_interval(std::chrono::hours(1));
    for (int i = 0; i < 3; ++i) pr.event(action_event(Num(i), "world", "reply(inspect, ok)"));
    CHECK(buf.syncs == 3);
  }
}
