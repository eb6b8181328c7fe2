// Unit tests of the check passes (check/passes.hpp), each on a small domain:
// names, values, GOLOG_rp, where beliefs may appear, fork names, loops that
// never wait, and the analyses.
#include <catch2/catch.hpp>

#include "../support/test_helpers.hpp"
#include "check/checker.hpp"
#include "check/passes.hpp"

using namespace pg;

namespace {

// The messages (severity first) check_domain reports for `src`, in order.
std::vector<std::string> check_messages(const std::string& src, check::CheckOptions opt = {}) {
  pgtest::World w(src);
  INFO(w.errors());
  REQUIRE(w.ok());
  support::Diagnostics diags;
  check::check_domain(w.d, diags, opt);
  diags.sort();
  std::vector<std::string> out;
  for (auto& d : diags.all())
    out.push_back(std::string(d.severity == support::Severity::Error ? "error: " : "warning: ") + d.message);
  return out;
}

bool has(const std::vector<std::string>& msgs, const std::string& part) {
  for (auto& m : msgs)
    if (m.find(part) != std::string::npos) return true;
  return false;
}

// A syntax term of `text`.
syntax::SynTerm syn(const std::string& text) {
  support::Diagnostics diags;
  uint32_t id = support::sources().add("<term>", "", text);
  syntax::SynTerm t;
  REQUIRE(syntax::parse_term(id, t, diags));
  return t;
}

}  // namespace

TEST_CASE("names pass: undefined names with the closest known one, arities", "[check][names]") {
  auto m = check_messages("fluent(loaded). fluent(at(L)). proc(fetch, nil). "
                          "proc(main, [fecth, ?(loadde), ?(at), ?(x)]).");
  CHECK(has(m, "error: undefined procedure or action 'fecth/0' (did you mean 'fetch'?)"));
  CHECK(has(m, "error: undefined fluent 'loadde' (did you mean 'loaded'?)"));
  CHECK(has(m, "error: fluent 'at' takes 1 argument, not 0"));
  CHECK(has(m, "error: undefined fluent 'x'"));
  CHECK_FALSE(has(m, "'x' (did you mean"));
  CHECK(m.size() == 4);
}

TEST_CASE("names pass: variables must be bound", "[check][names]") {
  auto m = check_messages("action(go(L)). proc(main, [go(X)]). proc(p(Y), go(Y)).");
  REQUIRE(m.size() == 1);
  CHECK(m[0] == "error: unbound variable 'X'");
}

TEST_CASE("values pass: domains, probabilities, the solve horizon, waitTime", "[check][values]") {
  auto m = check_messages("domain(room, [hall, lab]). fluent(loc, room). fluent(n, number). fluent(f). "
                          "proc(main, [?(loc = kitchen), prob(1.5, nil), assign(n, lots), waitTime(soon), waitTime(n)]).");
  CHECK(has(m, "error: value 'kitchen' is outside the domain of fluent 'loc' [hall, lab]"));
  CHECK(has(m, "error: probability 1.5 is outside [0,1]"));
  CHECK(has(m, "error: value 'lots' is not a number, but fluent 'n' is numeric"));
  CHECK(has(m, "error: waitTime(D) waits D seconds, but 'soon' is not a number"));
  CHECK(m.size() == 4);  // waitTime(n) with a numeric fluent is fine
}

TEST_CASE("values pass: waitTime of a fluent whose values are no numbers", "[check][values]") {
  // loc ranges over the room constants, so waitTime(loc) can never wait a
  // number of seconds: an error at check. dt's domain holds a number, and an
  // 'any' fluent may hold one: both are left to run time.
  auto m = check_messages("domain(room, [hall, lab]). fluent(loc, room). fluent(dt, [1, never]). fluent(x, any). "
                          "fluent(f). proc(main, [waitTime(loc), waitTime(dt), waitTime(x), waitTime(f)]).");
  CHECK(has(m, "error: waitTime(D) waits D seconds, but 'loc' is not a number (its values are hall, lab)"));
  CHECK(has(m, "error: waitTime(D) waits D seconds, but 'f' is not a number (it is a boolean fluent)"));
  CHECK(m.size() == 2);
}

TEST_CASE("values pass: initial values and distributions", "[check][values]") {
  auto m = check_messages("fluent(f). fluent(n, number). initially(f, maybe). initially(n, [0 : 1, 0 : 2]). "
                          "proc(main, nil).");
  CHECK(has(m, "error: initial value 'maybe' of boolean fluent 'f' must be true or false"));
  CHECK(has(m, "error: initial weights of 'n' are all zero"));
  CHECK(m.size() == 2);
}

TEST_CASE("rp pass: its own results, through procedures, not inside bel", "[check][rp]") {
  pgtest::World w("fluent(fl). fluent(seen). observable(seen). action(mark, [fl := true]). "
                  "proc(look, ?(fl)). proc(main, [?(bel(fl) > 0.5), ?(seen), look, mark, set(fl)]).");
  REQUIRE(w.ok());
  const auto* p = w.d.proc(ast::sym("main"), 0);
  auto vs = check::rp_violations(w.d, p->syn->args[1], "plan", "main");
  REQUIRE(vs.size() == 3);
  std::sort(vs.begin(), vs.end(), [](auto& a, auto& b) { return a.loc.col < b.loc.col; });
  CHECK(vs[0].message ==
        "the plan may test only observable fluents, constants and beliefs, but 'fl' is not observable (declare it "
        "with observable(fl) if it is)");  // in look
  CHECK(vs[1].message == "the plan may execute only actions that change observable fluents, but 'mark' changes 'fl'");
  CHECK(vs[2].message == "the plan may execute only actions that change observable fluents, but 'fl' is not observable");
}

TEST_CASE("rp pass: applied to main when it uses beliefs (Rp::Belief)", "[check][rp]") {
  check::CheckOptions opt;
  opt.rp = check::CheckOptions::Rp::Belief;
  CHECK(check_messages("fluent(fl). proc(main, ?(fl)).", opt).empty());
  auto m = check_messages("fluent(fl). proc(main, [?(bel(fl) > 0.5), ?(fl)]).", opt);
  REQUIRE(m.size() == 1);
  CHECK(has(m, "GOLOG_rp main program 'main' may test only observable fluents"));
}

TEST_CASE("belief places: not in process models nor poss conditions", "[check][beliefs]") {
  auto m = check_messages("fluent(fl). action(a). poss(a, btest(fl, 1)). proc(model, ?(bel(fl) > 0)). "
                          "process(p, model). proc(main, nil).");
  REQUIRE(m.size() == 2);
  CHECK(has(m, "error: a poss/2 condition may not use 'btest'"));
  CHECK(has(m, "error: a process model may not use 'bel' (in procedure 'model/0')"));
  // The controller may use beliefs.
  CHECK(check_messages("fluent(fl). observable(fl). proc(main, ?(bel(fl) > 0)).").empty());
}

TEST_CASE("fork pass: constant names that no process declares", "[check][fork]") {
  auto m = check_messages("proc(m, nil). process(nav, m). process(grab, m). "
                          "proc(main, [send(fork, navv), send(fork, nav), send(fork, X)]). proc(go(X), send(fork, X)).");
  REQUIRE(m.size() == 2);  // main's X is unbound (names pass); go's X is a variable: not checked
  CHECK(has(m, "warning: send(fork, navv) starts no process: no process/2 declares 'navv' (did you mean 'nav'?); "
               "the declared processes are 'grab' and 'nav'"));
  CHECK(has(m, "error: unbound variable 'X'"));
  auto none = check_messages("proc(main, send(fork, nav)).");
  REQUIRE(none.size() == 1);
  CHECK(none[0] == "warning: send(fork, nav) starts no process: no process/2 declares 'nav'; no process is declared");
}

TEST_CASE("loop pass: recursion and while loops that never wait", "[check][loops]") {
  const std::string src =
      "fluent(n, number). action(inc, [n := n + 1]). action(act). poss(act, n < 3). "
      "proc(loop, [inc, loop]). proc(self, self). proc(spin, while(true, inc)). proc(spin2, while(neg(false), [inc])). "
      "proc(count, if(n < 5, [inc, count])). proc(tick, [waitTime(1), tick]). proc(guarded, [act, guarded]). "
      "proc(poll, while(true, ?(n > 0))). proc(ends, while(true, print(x))). proc(bounded, while(n < 3, inc)). "
      "proc(maybe, prob(0.5, maybe, nil)). proc(both, if(n > 1, both, [inc, both])). "
      "proc(main, [count, tick]).";
  auto m = check_messages(src);
  CHECK(has(m, "procedure 'loop/0' calls itself on every path"));
  CHECK(has(m, "procedure 'self/0' calls itself on every path"));
  CHECK(has(m, "procedure 'both/0' calls itself on every path"));
  CHECK(std::count_if(m.begin(), m.end(), [](auto& x) { return x.find("this while loop never waits") != std::string::npos; }) == 2);
  CHECK(m.size() == 5);
  // From main only: count and tick (and waitTime) are fine.
  check::CheckOptions opt;
  opt.loops = check::CheckOptions::Loops::FromMain;
  CHECK(check_messages(src, opt).empty());
  opt.loops = check::CheckOptions::Loops::Off;
  CHECK(check_messages(src, opt).empty());
}

TEST_CASE("analyses: uses_belief follows procedures; is_formula", "[check][analyses]") {
  pgtest::World w("fluent(fl). fluent(n, number). proc(ask, ?(bel(fl) > 0.5)). proc(main, [ask]). proc(plain, nil).");
  REQUIRE(w.ok());
  CHECK(check::uses_belief(w.d, "main"));
  CHECK_FALSE(check::uses_belief(w.d, "plain"));
  CHECK_FALSE(check::uses_belief(w.d, "missing"));
  CHECK(check::is_formula(w.d, pgtest::term("fl")));
  CHECK(check::is_formula(w.d, pgtest::term("n > 1")));
  CHECK_FALSE(check::is_formula(w.d, pgtest::term("n")));
  CHECK_FALSE(check::is_formula(w.d, pgtest::term("bel(fl)")));
}

TEST_CASE("command-line terms: --truth, --query, --watch", "[check][cli]") {
  pgtest::World w("domain(room, [hall, lab]). fluent(fl). fluent(loc, room). fluent(n, number). "
                  "query(delivered, fl). proc(main, nil).");
  REQUIRE(w.ok());
  auto msgs = [&](auto fn, const std::string& text) {
    support::Diagnostics diags;
    fn(w.d, syn(text), diags);
    std::vector<std::string> out;
    for (auto& d : diags.all()) out.push_back(d.message);
    return out;
  };
  CHECK(msgs(check::check_truth, "fl = true").empty());
  CHECK(msgs(check::check_truth, "loc = lab").empty());
  CHECK(msgs(check::check_truth, "fl = maybe") ==
        std::vector<std::string>{"--truth fl=maybe: fluent 'fl' is boolean: its value is true or false, not 'maybe'"});
  CHECK(msgs(check::check_truth, "loc = cellar") ==
        std::vector<std::string>{"--truth loc=cellar: 'cellar' is not a value of fluent 'loc' (its values: hall, lab)"});
  CHECK(msgs(check::check_truth, "n = x") ==
        std::vector<std::string>{"--truth n=x: fluent 'n' is numeric: its value is a number, not 'x'"});
  CHECK(msgs(check::check_truth, "lco = lab") == std::vector<std::string>{"unknown fluent 'lco' (did you mean 'loc'?)"});
  CHECK(msgs(check::check_truth, "fl") ==
        std::vector<std::string>{"--truth expects fluent=value pairs separated by commas, e.g. 'fl=true,pa=false'"});
  CHECK(msgs(check::check_query, "delivred") ==
        std::vector<std::string>{"unknown name 'delivred': not a query/2 name or a fluent (did you mean 'delivered'?)"});
  CHECK(msgs(check::check_query, "dist(lco)") ==
        std::vector<std::string>{"unknown name 'lco': not a query/2 name or a fluent (did you mean 'loc'?)"});
  CHECK(msgs(check::check_query, "dist(loc)").empty());
  CHECK(msgs(check::check_watch, "neg(fl)").empty());
  CHECK(msgs(check::check_watch, "fll") == std::vector<std::string>{"undefined fluent 'fll' (did you mean 'fl'?)"});
  CHECK(msgs(check::check_watch, "n") ==
        std::vector<std::string>{"--watch needs a formula (its belief is printed), but 'n' is not one"});
}
