// Unit tests of the exact driver's compact keys (projection/exact_keys.hpp,
// docs/architecture.md "Compact keys"): a configuration in a bucket, the
// index or an end is held as its program and fluent part, its state being
// that of the fluent part at the structure's time. Two times that compare
// equal but are not the same number (an exact 4 and a double 4.0: double
// arithmetic that left the 64-bit integers) land in one bucket, and must
// stay two configurations there, as two states they are.
#include <catch2/catch.hpp>

#include <string>

#include "../support/projection_helpers.hpp"
#include "../support/test_helpers.hpp"
#include "projection/exact.hpp"
#include "projection/stepper.hpp"

using namespace pg;
using pg::projection::Limits;
using pg::projection::PlainStepper;
using pgtest::finals_by;
using pgtest::starts_for;
using pgtest::term;
using pgtest::World;

namespace {

// 1e19 is beyond the 64-bit integers: in double mode 1e19 - 1e19 + 4 is the
// double 4.0, which compares equal to the exact 4 of the other branch.
const char* kDomain = R"pg(
action(a).
proc(twice, [prob(0.5, waitTime(4), waitTime(1e19 - 1e19 + 4)), a, waitTime(1), a]).
proc(once, [prob(0.5, waitTime(4), waitTime(2 + 2)), a, waitTime(1), a]).
)pg";

}  // namespace

TEST_CASE("compact keys: equal times that are different numbers stay apart", "[compact]") {
  World w(kDomain);
  INFO(w.errors());
  REQUIRE(w.ok());
  Limits lim;
  for (const char* p : {"twice", "once"}) {
    INFO(p);
    const bool apart = std::string(p) == "twice";
    auto starts = starts_for(w, term(p));
    semantics::Engine ea(w.d), er(w.d);
    PlainStepper abs(ea, false), rel(er, true);
    auto oa = projection::project_exact<double>(abs, starts, lim);
    auto orl = projection::project_exact<double>(rel, starts, lim);
    REQUIRE_FALSE(oa.error);
    REQUIRE_FALSE(orl.error);
    // By hand: both branches run `a`, wait a second and run `a`; at time 4
    // they meet in one configuration only where the two times are the same
    // number (once: 2 + 2 is the exact 4). Either way all the mass ends at 5.
    CHECK(orl.final == 1.0);
    CHECK(orl.finals.size() == (apart ? 2u : 1u));
    CHECK(orl.stats.merges == (apart ? 0u : 1u));
    auto at = finals_by(w, orl, "start");
    CHECK(at.size() == 1);  // (5 and 5.0 print alike)
    CHECK(at["5"] == 1.0);
    // The same configurations as the absolute engine's, which keys by state.
    CHECK(orl.stats.configurations == oa.stats.configurations);
    CHECK(orl.stats.merges == oa.stats.merges);
    CHECK(orl.stats.transitions == oa.stats.transitions);
  }
}
