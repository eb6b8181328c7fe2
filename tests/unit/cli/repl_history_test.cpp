// The REPL's history (cli/repl_history.hpp): a stack of do/observe/time
// events that :undo pops and that is replayed from the initial belief.
//
// Hand computation (the paper, section 5.3; programs/shipreject.pg): the
// initial belief has Bel(fl) = 0.3. After send(fork, inspect), the fork's
// reply, time 10 and an 'ok' from the inspection, a flawed widget (0.3) says
// ok with probability 0.1 and a good one (0.7) always, so
// Bel(neg(fl)) = 0.7 / (0.7 + 0.3 * 0.1) = 70/73. Undoing the observation
// takes the belief back to the prior, Bel(fl) = 0.3; 'notok' after 'ok' at
// the same time has probability 0.
#include <catch2/catch.hpp>

#include "../support/test_helpers.hpp"
#include "belief/belief.hpp"
#include "cli/repl_history.hpp"
#include "projection/initial.hpp"

using namespace pg::cli::repl;
using pg::support::Num;
using pgtest::term;
using pg::ast::T;

TEST_CASE("History is a stack whose time is its last event's", "[cli]") {
  History h;
  CHECK(h.empty());
  CHECK(h.time() == Num(0));
  h.push(Event{false, term("send(fork, inspect)"), Num(0)});
  h.push(Event{false, term("tUpdate(10)"), Num(10)});
  h.push(Event{true, term("reply(inspect, ok)"), Num(10)});
  CHECK(h.events().size() == 3);
  CHECK(h.time() == Num(10));
  Event last = h.pop();
  CHECK(last.observe);
  CHECK(command_text(last) == "observe(reply(inspect,ok))");
  CHECK(h.time() == Num(10));
  Event clock = h.pop();
  CHECK(command_text(clock) == "time(10)");
  CHECK(h.time() == Num(0));  // back to the do at t=0
  CHECK(command_text(h.pop()) == "do(send(fork,inspect))");
  CHECK(h.empty());
  CHECK(h.time() == Num(0));
  h.push(Event{false, term("tUpdate(5)"), Num(5)});
  h.clear();
  CHECK(h.empty());
}

TEST_CASE("replay_events: the paper's 70/73 after an ok, and back to 0.3 after :undo", "[cli]") {
  pgtest::World w(pgtest::read_file(pgtest::repo_file("programs/shipreject.pg")));
  REQUIRE(w.ok());
  pg::belief::Updater<double> u(w.eng());
  auto init = pg::projection::initial_situations(w.eng());
  REQUIRE_FALSE(init.error);
  auto b0 = u.initial(init.situations);
  T fl = term("fl"), good = term("neg(fl)");
  CHECK(u.bel(b0, fl) == Approx(0.3));

  History h;
  h.push(Event{false, term("send(fork, inspect)"), Num(0)});
  h.push(Event{true, term("reply(fork, nil)"), Num(0)});
  h.push(Event{false, term("tUpdate(10)"), Num(10)});
  h.push(Event{true, term("reply(inspect, ok)"), Num(10)});
  auto b = replay_events(u, b0, h);
  REQUIRE(b);
  CHECK(u.bel(*b, good) == Approx(70.0 / 73.0));

  h.pop();  // :undo of the observation
  auto before = replay_events(u, b0, h);
  REQUIRE(before);
  CHECK(u.bel(*before, fl) == Approx(0.3));

  // An impossible observation: no configuration is about to say notok after ok.
  h.push(Event{true, term("reply(inspect, ok)"), Num(10)});
  h.push(Event{true, term("reply(inspect, notok)"), Num(10)});
  CHECK_FALSE(replay_events(u, b0, h));

  // The empty history is the initial belief itself.
  auto same = replay_events(u, b0, History{});
  REQUIRE(same);
  CHECK(*same == b0);
}
