// Unit test of the exact driver's carried time-point graphs
// (projection/exact_carry.cpp, docs/architecture.md "Carried time-point graphs"):
// where a time point's roots are the last one's (some gone, some new) and
// their summaries still hold, the driver keeps the last graph instead of
// replaying every root into a new one. It must change nothing: the same
// masses (bit for bit in double mode, where the order of every addition is
// the replays'), the same counts, and the binomial values by hand.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "../support/projection_helpers.hpp"
#include "../support/test_helpers.hpp"
#include "projection/exact.hpp"
#include "projection/stepper.hpp"
#include "support/weight.hpp"

using namespace pg;
using pg::support::Rational;
using pgtest::finals_by;
using pgtest::starts_for;
using pgtest::term;
using pgtest::World;

namespace {

// The coin loop counting heads for N seconds: at time t the roots are
// heads = 0..t, all but the new one (heads = t) replayed from summaries.
std::string coin_heads(int n) {
  return "fluent(heads, number).\n"
         "action(up, [heads := heads + 1]).\n"
         "action(down).\n"
         "proc(main, while(start < " + std::to_string(n) + ", [prob(0.5, up, down), waitTime(1)])).\n";
}

template <class W>
projection::Outcome<W> project(World& w, bool carry) {
  semantics::Engine e(w.d);
  projection::PlainStepper st(e, true);
  projection::Limits lim;
  lim.carry_graphs = carry;
  return projection::project_exact<W>(st, starts_for(w, term("main")), lim);
}

// The projection with the carried graphs and without.
template <class W>
struct OnOff {
  projection::Outcome<W> on, off;
};
template <class W>
OnOff<W> both(World& w) {
  OnOff<W> r{project<W>(w, true), project<W>(w, false)};
  REQUIRE_FALSE(r.on.error);
  REQUIRE_FALSE(r.off.error);
  CHECK(r.off.stats.carried == 0);
  return r;
}

template <class W>
void same_counts(const projection::Outcome<W>& a, const projection::Outcome<W>& b) {
  CHECK(a.stats.configurations == b.stats.configurations);
  CHECK(a.stats.transitions == b.stats.transitions);
  CHECK(a.stats.merges == b.stats.merges);
  CHECK(a.stats.peak_configurations == b.stats.peak_configurations);
  CHECK(a.stats.peak_config_bytes == b.stats.peak_config_bytes);
  CHECK(a.stats.replayed == b.stats.replayed);
}

}  // namespace

TEST_CASE("carried graphs: coin heads exactly, the binomial by hand", "[carry]") {
  const int n = 60;
  World w(coin_heads(n).c_str());
  INFO(w.errors());
  REQUIRE(w.ok());
  auto [on, off] = both<Rational>(w);
  // Every time point from t = 2 on carries the last one's graph (t = 0 has
  // one root, t = 1 is the first with two).
  CHECK(on.stats.carried == n - 2);
  CHECK(on.final == Rational(1));
  // P(heads = h) = C(60, h) / 2^60, by hand (C(60, h) fits in 64 bits).
  auto by = finals_by(w, on, "heads");
  REQUIRE(by.size() == n + 1);
  uint64_t c = 1;  // C(n, h)
  const Rational two60 = Rational(int64_t{1} << 30) * Rational(int64_t{1} << 30);
  for (int h = 0; h <= n; ++h) {
    INFO("heads = " << h);
    CHECK(by[std::to_string(h)] == Rational(static_cast<int64_t>(c)) / two60);
    c = c * static_cast<uint64_t>(n - h) / static_cast<uint64_t>(h + 1);
  }
  CHECK(finals_by(w, off, "heads") == by);
  same_counts(on, off);
}

TEST_CASE("carried graphs: roots whose weight runs out (double mode), bit for bit", "[carry]") {
  // In double mode C(t, 0) / 2^t is 0 from t = 1075 on: the lowest values of
  // heads drop out of the roots while new ones come in at the top, and the
  // carried graph loses the part only they reached.
  const int n = 1100;
  World w(coin_heads(n).c_str());
  INFO(w.errors());
  REQUIRE(w.ok());
  auto [on, off] = both<double>(w);
  CHECK(on.stats.carried > n / 2);
  CHECK(on.stats.carried_gone > 0);  // (the test reaches the case it tests)
  auto by = finals_by(w, on, "heads");
  // The same doubles, and the same counts.
  CHECK(on.final == off.final);
  CHECK(finals_by(w, off, "heads") == by);
  same_counts(on, off);
  // By hand: P(heads = 550) = C(1100, 550) / 2^1100, through lgamma.
  const double p = std::exp(std::lgamma(1101.0) - 2 * std::lgamma(551.0) - 1100 * std::log(2.0));
  CHECK(by["550"] == Approx(p).epsilon(1e-9));
  double mean = 0;
  for (auto& [v, q] : by) mean += std::stod(v) * q;
  CHECK(mean == Approx(550.0).epsilon(1e-12));
}

TEST_CASE("carried graphs: the order of every addition, bit for bit", "[carry]") {
  // Runs end at every second (stopped with probability 0.1 after each coin),
  // so the final mass is a sum over thousands of ends in the order the
  // propagation meets them, and each end's state is its own (its time):
  // any change in the order of the post-order changes its last bits. The
  // rounds of an expanded root and of a replayed one differ in order
  // (depth first, last child first, against the summary's first child
  // first), which is what the carried graph must reproduce.
  World w(R"pg(
fluent(heads, number).
fluent(stopped).
action(up, [heads := heads + 1]).
action(down).
proc(main, while(start < 300 & neg(stopped), [prob(0.5, up, down), prob(0.9, waitTime(1), set(stopped))])).
)pg");
  INFO(w.errors());
  REQUIRE(w.ok());
  auto [on, off] = both<double>(w);
  CHECK(on.stats.carried > 250);
  same_counts(on, off);
  // The same doubles: the whole mass, and each end's, in the same order.
  CHECK(on.final == off.final);
  REQUIRE(on.finals.size() == off.finals.size());
  bool same = true;
  for (size_t i = 0; i < on.finals.size(); ++i) same = same && on.finals[i].s == off.finals[i].s && on.finals[i].w == off.finals[i].w;
  CHECK(same);
  // By hand: a run stops at the first of its 300 rounds with probability
  // 0.1 each, so P(it stops before the loop's end) = 1 - 0.9^300, and its
  // heads count is binomial(k, 1/2) after k rounds: E[heads] = 0.5 E[k]
  // with E[k] = sum_{k=1..300} k 0.1 0.9^(k-1) + 300 0.9^300.
  double stopped = 0, ek = 0;
  for (int k = 1; k <= 300; ++k) {
    stopped += 0.1 * std::pow(0.9, k - 1);
    ek += k * 0.1 * std::pow(0.9, k - 1);
  }
  ek += 300 * std::pow(0.9, 300);
  CHECK(on.final == Approx(1.0).epsilon(1e-12));
  CHECK(stopped == Approx(1 - std::pow(0.9, 300)).epsilon(1e-12));
  auto st = finals_by(w, on, "stopped");
  CHECK(st["true"] == Approx(stopped).epsilon(1e-9));
  double mean = 0;
  for (auto& [v, q] : finals_by(w, on, "heads")) mean += std::stod(v) * q;
  CHECK(mean == Approx(0.5 * ek).epsilon(1e-9));
}

TEST_CASE("carried graphs: a time point's own propagation keeps its own order", "[carry]") {
  // tests/golden/numbers/json_round_trip.pg's plan `both`: by hand, in
  // binary floating point, P(twice) = 0.7 * 0.1 = 0.06999999999999999 and the
  // whole mass 0.3 + 0.63 + 0.06999999999999999 (in the order the runs end).
  // The first time point's graph may be carried (its post-order is then
  // rewritten for the next one), but its own propagation must follow its
  // own expansion's order, as without the carry.
  World w(R"pg(
fluent(twice).
proc(main, prob(0.7, [waitTime(1), prob(0.1, set(twice))])).
)pg");
  INFO(w.errors());
  REQUIRE(w.ok());
  auto [on, off] = both<double>(w);
  same_counts(on, off);
  CHECK(on.final == off.final);
  auto by = finals_by(w, on, "twice");
  CHECK(by == finals_by(w, off, "twice"));
  CHECK(by["true"] == 0.7 * 0.1);
  // The whole mass, added in the order the runs end: the 0.3 that does not
  // wait first (time 0), then at time 1 in the order of the expansion.
  const double a = (0.3 + 0.7 * 0.9) + 0.7 * 0.1, b = (0.3 + 0.7 * 0.1) + 0.7 * 0.9;
  CHECK((on.final == a || on.final == b));
}
