// Unit test of how the exact driver's whole-time-point summaries and the
// relative stepper's cache pay together (projection/summary.hpp,
// PlainStepper::caching, docs/architecture.md "Relative time"): where the
// summaries answer every root that comes back, the stepper's own cache sees
// only configurations that are new, and a replay counts as its hit; else it
// would give itself up after 2048 misses and every configuration after that
// would be walked.
#include <catch2/catch.hpp>

#include <cmath>

#include "../support/projection_helpers.hpp"
#include "../support/test_helpers.hpp"
#include "projection/exact.hpp"
#include "projection/stepper.hpp"

using namespace pg;
using pgtest::finals_by;
using pgtest::starts_for;
using pgtest::term;
using pgtest::World;

namespace {

// The coin loop counting heads for 700 seconds: heads takes t + 1 values at
// time t, a new one every second.
const char* kDomain = R"pg(
fluent(heads, number).
action(up, [heads := heads + 1]).
action(down).
proc(main, while(start < 700, [prob(0.5, up, down), waitTime(1)])).
)pg";

}  // namespace

TEST_CASE("summaries: a replayed root counts as a hit of the stepper's cache", "[summaries]") {
  World w(kDomain);
  INFO(w.errors());
  REQUIRE(w.ok());
  semantics::Engine e(w.d);
  projection::PlainStepper st(e, true);
  st.set_footprints(false);  // (then a new value of heads is walked: the cache sees only misses)
  auto o = projection::project_exact<double>(st, starts_for(w, term("main")), projection::Limits{});
  REQUIRE_FALSE(o.error);
  // By hand: all the mass ends at time 700, heads binomial(700, 1/2):
  // E[heads] = 350, P(heads = 0) = 2^-700.
  CHECK(std::fabs(o.final - 1.0) < 1e-9);
  auto by = finals_by(w, o, "heads");
  CHECK(by.size() == 701);
  double mean = 0;
  for (auto& [v, p] : by) mean += std::stod(v) * p;
  CHECK(std::fabs(mean - 350.0) < 1e-6);
  CHECK(std::fabs(std::log2(by["0"]) + 700) < 1e-9);
  // A value h of heads brings five new configurations, at the second it is
  // first reached: the wait after the jump, the loop's test passed, the two
  // branches of prob and the wait after the action ([nil, waitTime(1), ..]
  // with h, reached from h - 1 by up). The cache is direct-mapped (a later
  // resolution can take a slot and the earlier one is walked again), so
  // allow twice that: at most ten walks per value. Given up, the stepper
  // would walk every configuration from the 2048th miss on (about 1.1
  // million).
  CHECK(st.cache_misses() <= 10 * 701);
  CHECK(st.cache_misses() > 2048);  // (the test reaches the rule it tests)
}
