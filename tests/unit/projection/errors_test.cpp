// Errors as values (issue 9): a runtime error of the program is handed up by
// the drivers in their results (Report::error, Policy::error,
// InitialSituations::error), never thrown past them. The expected messages
// are the spec's (LANGUAGE.md: division by zero and an initial belief with
// no final run are runtime errors).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "../support/test_helpers.hpp"
#include "projection/closed_loop.hpp"
#include "projection/initial.hpp"
#include "projection/policy.hpp"
#include "projection/report.hpp"
#include "projection/sampling.hpp"

using namespace pg;
using pg::projection::Limits;
using pgtest::term;
using pgtest::World;

namespace {

bool mentions(const std::optional<semantics::RuntimeError>& e, const std::string& text) {
  return e && e->message.find(text) != std::string::npos;
}

}  // namespace

TEST_CASE("an outcome's error is the report's", "[projection][errors]") {
  World w("proc(main, nil).");
  REQUIRE(w.ok());
  projection::Outcome<double> o;
  o.error = true;
  o.error_message = "no progress: a loop";
  auto r = projection::make_report<double>(w.eng(), o, {}, false, nullptr);
  REQUIRE(r.error);
  CHECK(r.error->message == "no progress: a loop");
}

TEST_CASE("a query that is an error in a final state is the report's error", "[projection][errors]") {
  World w("fluent(n, number). initially(n, 0). proc(main, nil).");
  REQUIRE(w.ok());
  projection::PlainStepper st(w.eng());
  std::vector<projection::Start> starts;
  for (auto& [wt, s] : w.eng().initial_states()) starts.push_back({wt, projection::Config{term("main"), s, nullptr, 0}});
  auto o = projection::project_exact<double>(st, starts, Limits{});
  REQUIRE_FALSE(o.error);
  std::vector<projection::QuerySpec> qs{{"q", term("1 / n")}};  // n = 0 in the one final state
  auto r = projection::make_report<double>(w.eng(), o, qs, false, nullptr);
  CHECK(mentions(r.error, "division by zero"));
  CHECK(w.eng().belief() == nullptr);  // the engine is left as it was
}

TEST_CASE("initial_situations: an empty prior is a value, not a throw", "[projection][errors]") {
  World w("fluent(f). initially(f, [0.5 : true, 0.5 : false]). initial_belief(?(false)). proc(main, nil).");
  REQUIRE(w.ok());
  auto is = projection::initial_situations(w.eng());
  CHECK(mentions(is.error, "initial_belief program has no final run"));
  CHECK(is.situations.empty());
  World ok("fluent(f). initially(f, [0.5 : true, 0.5 : false]). initial_belief(?(f)). proc(main, nil).");
  auto good = projection::initial_situations(ok.eng());
  REQUIRE_FALSE(good.error);
  CHECK(good.situations.size() == 1);  // conditioned on f: one situation, weight 1
}

TEST_CASE("the drivers hand a run's error up in the report", "[projection][errors]") {
  // Both initial situations reach ?(1/0 > 0): every driver ends with that error.
  World w("fluent(f). initially(f, [0.5 : true, 0.5 : false]). proc(main, ?(1/0 > 0)).");
  REQUIRE(w.ok());
  auto is = projection::initial_situations(w.eng());
  REQUIRE_FALSE(is.error);
  pg::ast::T prog = term("main");
  projection::SampleOptions so;
  so.samples = 20;
  so.threads = 2;
  auto sampled = projection::project_sampled(w.d, is.situations, prog, Limits{}, {}, so);
  CHECK(mentions(sampled.error, "division by zero"));
  auto threads = projection::project_exact_threads<double>(w.d, is.situations, prog, false, Limits{}, {}, 2, false);
  CHECK(mentions(threads.error, "division by zero"));
  auto closed = projection::project_closed_loop<double>(w.eng(), is.situations, prog, Limits{}, {}, false, false);
  CHECK(mentions(closed.error, "division by zero"));
  pg::belief::Updater<double> u(w.eng());
  auto starts = projection::closed_loop_starts(u, is.situations, prog);
  auto pol = projection::build_policy<double>(w.eng(), u, starts, Limits{}, {}, false);
  CHECK(mentions(pol.error, "division by zero"));
}
