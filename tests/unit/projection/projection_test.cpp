// Unit tests of projection/: exact projection with merging vs naive
// enumeration, exact expectations, limits, and the Wilson interval.
#include <catch2/catch.hpp>

#include <map>
#include <string>
#include <vector>

#include "../support/projection_helpers.hpp"
#include "../support/test_helpers.hpp"
#include "projection/closed_loop.hpp"
#include "projection/exact.hpp"
#include "projection/initial.hpp"
#include "projection/report.hpp"
#include "projection/sampling.hpp"
#include "projection/stepper.hpp"
#include "support/weight.hpp"

using namespace pg;
using pg::projection::Limits;
using pg::projection::Outcome;
using pg::projection::PlainStepper;
using pg::projection::Start;
using pg::support::Num;
using pg::support::Rational;
using pgtest::starts_for;
using pgtest::term;
using pgtest::World;
using pg::ast::T;
using pg::semantics::State;

namespace {

// Final mass by the value of the number fluent `h` in the final state.
template <class W>
std::map<std::string, W> finals_by_number(World& w, const Outcome<W>& o, const char* expr) {
  std::map<std::string, W> m;
  for (auto& f : o.finals) m[w.eng().value(term(expr), f.s)->num.to_string()] += f.w;
  return m;
}

const char* kCoins = R"pg(
fluent(h, number).
fluent(c).
action(up, [h := h + 1]).
action(down).
proc(coins, [prob(0.3, up, down), prob(0.5, up, down), prob(0.2, up, down)]).
proc(coinsBlock, [prob(0.3, up, down), prob(0.5, up, down), prob(0.2, up, down),
                  if(h >= 2, ?(c))]).
proc(coinsTimed, [prob(0.3, up, down), waitTime(1), prob(0.5, up, down), waitTime(1),
                  prob(0.2, up, down)]).
proc(walk(N), while(start < N, [prob(0.5, up, down), waitTime(1)])).
proc(late, prob(0.5, waitTime(10), nil)).
initially(c, [0.5 : true, 0.5 : false]).
)pg";

// The random walk alone (one initial situation).
const char* kWalk = R"pg(
fluent(h, number).
action(up, [h := h + 1]).
action(down).
proc(walk(N), while(start < N, [prob(0.5, up, down), waitTime(1)])).
)pg";

}  // namespace

TEST_CASE("projection: exact and naive agree on three coins", "[projection]") {
  World w(kCoins);
  INFO(w.errors());
  REQUIRE(w.ok());
  for (const char* name : {"coins", "coinsTimed"}) {
    INFO(name);
    PlainStepper st(w.eng());
    auto starts = starts_for(w, term(name));
    Limits lim;
    auto ex = projection::project_exact<Rational>(st, starts, lim);
    auto nv = projection::project_naive<Rational>(st, starts, lim);
    REQUIRE_FALSE(ex.error);
    REQUIRE_FALSE(nv.error);
    CHECK(ex.final == Rational(1));
    CHECK(nv.final == Rational(1));
    CHECK(ex.blocked == Rational(0));
    CHECK(ex.cut == Rational(0));
    // P(h = 0) = .7*.5*.8 = .28; P(h = 3) = .3*.5*.2 = .03;
    // P(h = 1) = .3*.5*.8 + .7*.5*.8 + .7*.5*.2 = .12 + .28 + .07 = .47;
    // P(h = 2) = .3*.5*.8 + .3*.5*.2 + .7*.5*.2 = .12 + .03 + .07 = .22.
    auto me = finals_by_number(w, ex, "h");
    auto mn = finals_by_number(w, nv, "h");
    CHECK(me == mn);
    CHECK(me["0"] == Rational(28, 100));
    CHECK(me["1"] == Rational(47, 100));
    CHECK(me["2"] == Rational(22, 100));
    CHECK(me["3"] == Rational(3, 100));
    // Each final configuration (state) appears once in both, with equal mass.
    std::map<const void*, Rational> fe, fn;
    for (auto& f : ex.finals) fe[f.s] += f.w;
    for (auto& f : nv.finals) fn[f.s] += f.w;
    CHECK(fe == fn);
    CHECK(ex.finals.size() == fe.size());  // merged by state
    // 2 values of c x 4 values of h (times are equal within each program).
    CHECK(fe.size() == 8);
    // Naive enumeration expands every run; exact merges.
    CHECK(nv.stats.configurations > ex.stats.configurations);
  }
}

TEST_CASE("projection: exact and naive agree on blocked mass", "[projection]") {
  World w(kCoins);
  REQUIRE(w.ok());
  PlainStepper st(w.eng());
  auto starts = starts_for(w, term("coinsBlock"));
  Limits lim;
  auto ex = projection::project_exact<Rational>(st, starts, lim);
  auto nv = projection::project_naive<Rational>(st, starts, lim);
  REQUIRE_FALSE(ex.error);
  REQUIRE_FALSE(nv.error);
  // Blocked: h >= 2 (0.22 + 0.03 = 0.25) and neg(c) (0.5): 0.125. Final: 0.875.
  CHECK(ex.blocked == Rational(1, 8));
  CHECK(ex.final == Rational(7, 8));
  CHECK(nv.blocked == ex.blocked);
  CHECK(nv.final == ex.final);
  CHECK(ex.blockeds.size() == 2);  // h = 2 and h = 3, both with neg(c)
}

TEST_CASE("projection: random walk E[h] = N/2 and P(h = N) = 1/2^N exactly", "[projection]") {
  World w(kWalk);
  REQUIRE(w.ok());
  const int N = 10;
  PlainStepper st(w.eng());
  auto starts = starts_for(w, term("walk(10)"));
  Limits lim;
  auto o = projection::project_exact<Rational>(st, starts, lim);
  INFO(o.error_message);
  REQUIRE_FALSE(o.error);
  CHECK(o.final == Rational(1));
  // Directly from the finals: binomial(10, 1/2).
  Rational eh(0), ptop(0);
  for (auto& f : o.finals) {
    CHECK(f.s->start == Num(N));  // every run ends at time N
    Num h = w.eng().number_value(term("h"), f.s);
    eh += f.w * support::weight_from<Rational>(h);
    if (h == Num(N)) ptop += f.w;
  }
  CHECK(eh == Rational(N, 2));
  CHECK(ptop == Rational(1, 1024));
  // Through make_report (exact texts).
  std::vector<projection::QuerySpec> qs{{"eh", term("h")}, {"top", term("h = 10")}, {"half", term("h >= 5")}};
  auto r = projection::make_report<Rational>(w.eng(), o, qs, true, {});
  REQUIRE(r.queries.size() == 3);
  CHECK_FALSE(r.queries[0].probability);
  CHECK(r.queries[0].exact == "5");
  CHECK(r.queries[1].probability);
  CHECK(r.queries[1].exact == "1/1024");
  // P(h >= 5) = (C(10,5)+...+C(10,10))/1024 = (252+210+120+45+10+1)/1024 = 638/1024 = 319/512.
  CHECK(r.queries[2].exact == "319/512");
  CHECK(r.final_exact == "1");
  CHECK(r.blocked_exact == "0");
  // Merging: the 2^10 = 1024 runs collapse to (h, time) configurations, O(N^2).
  CHECK(o.finals.size() == 11);  // h = 0..10
  CHECK(o.stats.configurations < 1024 / 2);
  CHECK(o.stats.merges > 0);
}

TEST_CASE("projection: merging keeps a long random walk polynomial", "[projection]") {
  World w(kWalk);
  REQUIRE(w.ok());
  PlainStepper st(w.eng());
  auto starts = starts_for(w, term("walk(40)"));
  auto o = projection::project_exact<Rational>(st, starts, Limits{});
  REQUIRE_FALSE(o.error);
  // 2^40 runs; (h, time) pairs <= 41*41, a few program positions each: a few thousand at most.
  CHECK(o.stats.configurations < 100000);
  Rational top(0);
  for (auto& f : o.finals)
    if (w.eng().number_value(term("h"), f.s) == Num(40)) top += f.w;
  Rational expect(1);
  for (int i = 0; i < 40; ++i) expect /= 2;
  CHECK(top == expect);
  // The double engine agrees: E[h] = 20.
  auto od = projection::project_exact<double>(st, starts, Limits{});
  REQUIRE_FALSE(od.error);
  double eh = 0;
  for (auto& f : od.finals) eh += f.w * w.eng().number_value(term("h"), f.s).to_double();
  CHECK(eh == Approx(20.0));
}

TEST_CASE("projection: the horizon cuts mass", "[projection]") {
  World w(kCoins);
  REQUIRE(w.ok());
  PlainStepper st(w.eng());
  Limits lim;
  lim.horizon.emplace(5);
  // late = prob(0.5, waitTime(10), nil): the waiting half would jump to 10 > 5: cut.
  auto o = projection::project_exact<Rational>(st, starts_for(w, term("late")), lim);
  REQUIRE_FALSE(o.error);
  CHECK(o.final == Rational(1, 2));
  CHECK(o.cut == Rational(1, 2));
  CHECK(o.blocked == Rational(0));
  auto n = projection::project_naive<Rational>(st, starts_for(w, term("late")), lim);
  CHECK(n.final == Rational(1, 2));
  CHECK(n.cut == Rational(1, 2));
  // The walk to 10 with horizon 5: every run is cut.
  auto ow = projection::project_exact<Rational>(st, starts_for(w, term("walk(10)")), lim);
  REQUIRE_FALSE(ow.error);
  CHECK(ow.cut == Rational(1));
  CHECK(ow.final == Rational(0));
  // Horizon 10 is not passed by a jump to 10: all final.
  lim.horizon = Num(10);
  auto ok = projection::project_exact<Rational>(st, starts_for(w, term("late")), lim);
  CHECK(ok.final == Rational(1));
}

TEST_CASE("projection: max_steps cuts runs", "[projection]") {
  World w(kCoins);
  REQUIRE(w.ok());
  PlainStepper st(w.eng());
  Limits lim;
  // coins takes 6 STEPs (3 tosses, 3 actions): with 6 all are final, with 5 all are cut.
  lim.max_steps = 6;
  auto o6 = projection::project_exact<Rational>(st, starts_for(w, term("coins")), lim);
  REQUIRE_FALSE(o6.error);
  CHECK(o6.final == Rational(1));
  lim.max_steps = 5;
  auto o5 = projection::project_exact<Rational>(st, starts_for(w, term("coins")), lim);
  REQUIRE_FALSE(o5.error);
  CHECK(o5.cut == Rational(1));
  auto n5 = projection::project_naive<Rational>(st, starts_for(w, term("coins")), lim);
  CHECK(n5.cut == Rational(1));
}

TEST_CASE("projection: max_configs gives an error outcome, not a crash", "[projection]") {
  World w(kCoins);
  REQUIRE(w.ok());
  PlainStepper st(w.eng());
  Limits lim;
  lim.max_configs = 5;
  auto o = projection::project_exact<Rational>(st, starts_for(w, term("walk(10)")), lim);
  CHECK(o.error);
  CHECK(o.error_message.find("max-configs") != std::string::npos);
  auto n = projection::project_naive<double>(st, starts_for(w, term("walk(10)")), lim);
  CHECK(n.error);
}

TEST_CASE("projection: config_weight counts the programs running beyond two", "[projection][limits]") {
  // By hand: one program 1; a withPol or conc of two (the plan beside the
  // kernel) 1; three leaves 2; four leaves, as the running head of a
  // sequence, 3; a chain of 10 withPols has 11 leaves: 10.
  CHECK(projection::config_weight(term("a")) == 1);
  CHECK(projection::config_weight(term("withPol(p, q)")) == 1);
  CHECK(projection::config_weight(term("conc(conc(a, b), c)")) == 2);
  CHECK(projection::config_weight(term("[conc(a, conc(b, withPol(c, d))), e]")) == 3);
  std::string chain = "z";
  for (int i = 0; i < 10; ++i) chain = "withPol(p" + std::to_string(i) + ", " + chain + ")";
  CHECK(projection::config_weight(term(chain)) == 10);
}

TEST_CASE("projection: --max-configs bounds a closed loop that forks without waiting", "[projection][limits]") {
  // Issue 14: a belief-based loop that forks a process on every round and
  // never waits. At t = 0 each configuration runs one more process model
  // than its parent's parent (a round is the controller's send and the
  // kernel's reply(fork, nil), and the kernel's test), so a step costs time
  // in proportion to its depth; counting configurations alone, the limit
  // 10000 let 10000 of them be expanded (75-90 s). Counted with their
  // processes, the i-th configuration of a chain weighs at least i/3, and
  // the sum passes 10000 before i = 250 in each of the two chains (one per
  // initial situation): fewer than 1000 configurations are expanded.
  World w(R"pg(
domain(door, [left, right]).
fluent(tiger, door).
initially(tiger, [0.5 : left, 0.5 : right]).
proc(listenProc, [waitTime(1), if(tiger = left, prob(0.85, reply(hear, left), reply(hear, right)),
                                                prob(0.85, reply(hear, right), reply(hear, left)))]).
process(listen, listenProc).
proc(main, while(bel(tiger = left) < 0.999999, send(fork, listen))).
)pg");
  REQUIRE(w.ok());
  Limits lim;
  lim.max_configs = 10000;
  lim.horizon = Num(20);
  lim.max_steps = 10000;
  belief::Updater<double> u(w.eng());
  projection::ClosedStepper<double> st(w.eng(), u, projection::solve_options(lim));
  auto init_r = projection::initial_situations(w.eng());
  REQUIRE_FALSE(init_r.error);
  auto& init = init_r.situations;
  REQUIRE(init.size() == 2);
  auto o = projection::project_exact<double>(st, projection::closed_loop_starts(u, init, term("main")), lim);
  REQUIRE(o.error);
  CHECK(o.error_message == "more than 10000 configurations are live (--max-configs); projection stopped");
  CHECK(o.stats.configurations < 1000);
}

TEST_CASE("projection: a loop without progress in time is an error outcome", "[projection]") {
  World w(R"pg(
action(a).
proc(spin, while(true, a)).
)pg");
  REQUIRE(w.ok());
  PlainStepper st(w.eng());
  auto o = projection::project_exact<double>(st, starts_for(w, term("spin")), Limits{});
  CHECK(o.error);
  CHECK(o.error_message.find("no progress") != std::string::npos);
}

TEST_CASE("projection: Wilson interval", "[projection][sampling]") {
  // k = 50, n = 100: p = 0.5, z = 1.96, centre = 0.5,
  // half = z*sqrt(p(1-p)/n + z^2/(4n^2)) / (1 + z^2/n) = 1.96*0.050951/1.038415 = 0.09617.
  auto [lo, hi] = projection::wilson(50, 100);
  CHECK(lo == Approx(0.4038).margin(1e-4));
  CHECK(hi == Approx(0.5962).margin(1e-4));
  // k = 0: the lower end is 0; the upper is z^2/(n + z^2) = 3.8415/103.8415 = 0.0370.
  auto [lo0, hi0] = projection::wilson(0, 100);
  CHECK(lo0 == Approx(0.0).margin(1e-12));
  CHECK(hi0 == Approx(0.0370).margin(1e-4));
  auto [lo1, hi1] = projection::wilson(100, 100);
  CHECK(hi1 == Approx(1.0).margin(1e-12));
  CHECK(lo1 == Approx(1 - 0.0370).margin(1e-4));
}

TEST_CASE("projection: a long loop neither nests deeper nor hits a depth limit", "[projection]") {
  // 25000 iterations (more than the engine's 20000-level recursion limit): every
  // run is final with n = 25000, and the remaining program stays shallow.
  World w(R"pg(
fluent(n, number).
action(inc, [n := n + 1]).
proc(loop, [while(start < 25000, [inc, waitTime(1)]), inc]).
)pg");
  REQUIRE(w.ok());
  PlainStepper st(w.eng());
  auto o = projection::project_exact<Rational>(st, starts_for(w, term("loop")), Limits{});
  INFO(o.error_message);
  REQUIRE_FALSE(o.error);
  CHECK(o.final == Rational(1));
  REQUIRE(o.finals.size() == 1);
  CHECK(w.eng().number_value(term("n"), o.finals[0].s) == Num(25001));
  CHECK(o.finals[0].s->start == Num(25000));
  // The program after k iterations has bounded depth.
  projection::Config c{term("[while(true, [inc, ?(true)]), inc]"), w.s0(), nullptr, 0};
  uint32_t max_depth = 0;
  for (int i = 0; i < 200; ++i) {
    auto r = st.resolve(c);
    REQUIRE(r.kind == projection::Resolution::Step);
    c = r.ch[0].c;
    max_depth = std::max(max_depth, c.prog->depth);
  }
  CHECK(max_depth < 20);
}

TEST_CASE("projection: the no-progress error names the loop's own source line", "[projection][!mayfail]") {
  // LANGUAGE.md section 4: "A configuration that recurs at the same time ... is
  // reported as an error naming the loop's source line". The loop is the
  // recursive procedure on line 3 of loop.pg, not a line of the prelude.
  World w("action(a).\n"
          "\n"
          "proc(rec, [a, rec]).\n",
          "loop.pg");
  REQUIRE(w.ok());
  PlainStepper st(w.eng());
  auto o = projection::project_exact<double>(st, starts_for(w, term("rec")), Limits{});
  REQUIRE(o.error);
  CHECK(o.error_message.find("no progress") != std::string::npos);
  REQUIRE(o.error_loc.known());
  CHECK(pg::support::sources().get(o.error_loc.file).name == "loop.pg");
  CHECK(o.error_loc.line == 3);
}

TEST_CASE("projection: the no-progress error names this domain's line, not an earlier identical term's",
          "[projection][!mayfail]") {
  // Terms are interned process-wide and keep the location where they were first
  // read, so `while(true, a)` read earlier by another domain (the test above, in
  // first.pg) is reported there. Here the loop is on line 2 of spin.pg.
  World w1("action(a).\n\n\nproc(other, while(true, a)).\n", "first.pg");
  REQUIRE(w1.ok());
  World w2("action(a).\nproc(spin, while(true, a)).\n", "spin.pg");
  REQUIRE(w2.ok());
  PlainStepper st2(w2.eng());
  auto o2 = projection::project_exact<double>(st2, starts_for(w2, term("spin")), Limits{});
  REQUIRE(o2.error);
  REQUIRE(o2.error_loc.known());
  CHECK(pg::support::sources().get(o2.error_loc.file).name == "spin.pg");
  CHECK(o2.error_loc.line == 2);
}

TEST_CASE("projection: closed loop of the paper's savePaint", "[projection][closed_loop]") {
  // savePaint inspects while Bel(fl) is neither 1 nor <= 0.001. Bel(fl) after
  // 0, 1, 2, 3 OKs: 3/10, 3/73, 3/703, 3/7003 (<= 0.001): at most 3 inspections.
  // Good widget (0.7): 3 OKs, 3 inspections. Flawed (0.3): notok at the first
  // (0.9, 1 inspection), second (0.1*0.9, 2) or third (0.01*0.9, 3), or three OKs
  // (0.001, 3, then shipped: falsely). E[inspections] = 0.7*3 + 0.3*(0.9*1 + 0.09*2 + 0.009*3 + 0.001*3)
  // = 2.1 + 0.3*1.11 = 2.433.
  // P(falsely shipped) = 0.3*0.001 = 3/10000; painting succeeds with 0.95.
  World w(pgtest::read_file(pgtest::repo_file("programs/shipreject.pg")), "shipreject.pg");
  INFO(w.errors());
  REQUIRE(w.ok());
  auto init = w.eng().initial_states();
  T prog = ast::compound("withPol", {term("kernelProc"), term("savePaint")});
  std::vector<projection::QuerySpec> qs{{"insp", term("inspections")},
                                        {"atMost3", term("inspections =< 3")},
                                        {"falselyShipped", term("fl & er")},
                                        {"wronglyRejected", term("neg(fl) & er")},
                                        {"painted", term("pa")}};
  auto r = projection::project_closed_loop<Rational>(w.eng(), init, prog, Limits{}, qs, false, true);
  CHECK(r.final_exact == "1");
  REQUIRE(r.queries.size() == 5);
  CHECK(r.queries[0].exact == "2433/1000");
  CHECK(r.queries[1].exact == "1");
  CHECK(r.queries[2].exact == "3/10000");
  CHECK(r.queries[3].exact == "0");
  CHECK(r.queries[4].exact == "19/20");
}

TEST_CASE("projection: collecting terms between time points changes no number", "[projection][gc]") {
  World w(kWalk);
  REQUIRE(w.ok());
  PlainStepper st(w.eng());
  auto starts = starts_for(w, term("walk(20)"));
  Limits every;
  every.collect_min = 1;  // collect whenever the young generation has doubled
  auto o = projection::project_exact<Rational>(st, starts, every);
  INFO(o.error_message);
  REQUIRE_FALSE(o.error);
  CHECK(o.stats.collections >= 3);
  CHECK(o.stats.collected > 0);
  // h ~ Binomial(20, 1/2): P(h = 10) = C(20,10)/2^20 = 184756/1048576, P(h = 20) = 1/1048576.
  std::map<int64_t, Rational> by_h;
  for (auto& f : o.finals) {
    CHECK(f.s->start == Num(20));
    by_h[w.eng().number_value(term("h"), f.s).as_int64().value()] += f.w;
  }
  CHECK(by_h.size() == 21);
  CHECK(by_h[10] == Rational(184756, 1048576));
  CHECK(by_h[20] == Rational(1, 1048576));
  CHECK(by_h[0] == Rational(1, 1048576));
  // Without collection: the same configurations, transitions and masses.
  Limits none;
  none.collect_min = 0;
  auto o2 = projection::project_exact<Rational>(st, starts, none);
  REQUIRE_FALSE(o2.error);
  CHECK(o2.stats.collections == 0);
  CHECK(o2.stats.configurations == o.stats.configurations);
  CHECK(o2.stats.transitions == o.stats.transitions);
  std::map<int64_t, Rational> by_h2;
  for (auto& f : o2.finals) by_h2[w.eng().number_value(term("h"), f.s).as_int64().value()] += f.w;
  CHECK(by_h2 == by_h);
  // The engine still works on terms made before and after the collections.
  auto o3 = projection::project_exact<Rational>(st, starts_for(w, term("walk(3)")), every);
  REQUIRE_FALSE(o3.error);
  Rational top(0);
  for (auto& f : o3.finals)
    if (w.eng().number_value(term("h"), f.s) == Num(3)) top += f.w;
  CHECK(top == Rational(1, 8));
}

namespace {
// A stepper whose configurations gain an aux component (as a closed loop's
// may), so that the exact driver's compact keys fall back to whole
// configurations: the start (aux null) steps twice, with 1/4 and 3/4, to the
// same configuration with aux &x (one merge); that one jumps to time 1 with
// aux &y, which is final.
struct AuxStepper : projection::Stepper {
  semantics::Engine& e;
  int x = 0, y = 0;
  explicit AuxStepper(semantics::Engine& eng) : e(eng) {}
  semantics::Engine& engine() override { return e; }
  projection::Resolution resolve(const projection::Config& c) override {
    projection::Resolution r;
    r.at = c;
    if (!c.aux) {
      r.kind = projection::Resolution::Step;
      r.n = 2;
      r.ch[0].p = Num::ratio(1, 4);
      r.ch[1].p = Num::ratio(3, 4);
      r.ch[0].c = r.ch[1].c = projection::Config{c.prog, c.s, &x, 0};
    } else if (c.aux == &x) {
      r.kind = projection::Resolution::Jump;
      r.time = Num(1);
      r.at = projection::Config{c.prog, semantics::with_start(c.s, Num(1)), &y, 0};
    } else {
      r.kind = projection::Resolution::Final;
    }
    return r;
  }
};
}  // namespace

TEST_CASE("projection: configurations that gain an aux component merge and move as whole ones", "[projection][keys]") {
  World w(kWalk, "walk.pg");
  REQUIRE(w.ok());
  AuxStepper st(w.eng());
  auto starts = starts_for(w, term("nil"));
  REQUIRE(starts.size() == 1);
  for (bool steps : {false, true}) {
    Limits lim;
    if (steps) lim.max_steps = 10;  // (whole configurations as keys from the start)
    auto o = projection::project_exact<Rational>(st, starts, lim);
    REQUIRE_FALSE(o.error);
    CHECK(o.final == Rational(1));
    CHECK(o.stats.configurations == 3);  // the start, aux x at 0, aux y at 1
    CHECK(o.stats.transitions == 3);     // two steps, one jump
    CHECK(o.stats.merges == 1);          // the second step's child
    REQUIRE(o.finals.size() == 1);
    CHECK(o.finals[0].aux == &st.y);
    CHECK(o.finals[0].s->start == Num(1));
    auto d = projection::project_exact<double>(st, starts, lim);
    CHECK(d.final == 1.0);
    CHECK(d.stats.merges == 1);
  }
}
