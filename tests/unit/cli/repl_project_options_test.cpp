// The options of the REPL's project(P, Options) (cli/repl_project_options.hpp),
// on programs/shipreject.pg, whose six query/2 clauses are, in order,
// falselyShipped, wronglyRejected, painted, processed, duration and
// inspectionsMade. Expected values read off the option list by hand.
#include <catch2/catch.hpp>
#include <string>

#include "../support/test_helpers.hpp"
#include "cli/repl_project_options.hpp"

using namespace pg::cli::repl;
using pg::support::Num;

namespace {

struct Reading {
  bool ok = false;
  ProjectOptions po;
  std::string message;  // the first diagnostic's, if any
};

Reading read(pgtest::World& w, const std::string& opts, Num now = Num(0)) {
  pg::support::Diagnostics diags;
  uint32_t id = pg::support::sources().add("opts.pg", "", opts);
  pg::syntax::SynTerm syn;
  REQUIRE(pg::syntax::parse_term(id, syn, diags));
  Reading r;
  r.ok = read_project_options(w.d, w.eng(), w.s0(now), now, syn, r.po, diags);
  if (!diags.all().empty()) r.message = diags.all().front().message;
  return r;
}

std::vector<std::string> names(const ProjectOptions& po) {
  std::vector<std::string> out;
  for (auto& q : po.queries) out.push_back(q.name);
  return out;
}

const std::vector<std::string> kDomainQueries{"falselyShipped", "wronglyRejected", "painted",
                                              "processed",      "duration",        "inspectionsMade"};

}  // namespace

TEST_CASE("project options: none given means no limits and the domain's queries", "[cli]") {
  pgtest::World w(pgtest::read_file(pgtest::repo_file("programs/shipreject.pg")));
  REQUIRE(w.ok());
  for (const char* empty : {"[]"}) {
    Reading r = read(w, empty);
    REQUIRE(r.ok);
    CHECK_FALSE(r.po.lim.horizon);
    CHECK_FALSE(r.po.lim.max_steps);
    CHECK_FALSE(r.po.lim.explain);
    CHECK(names(r.po) == kDomainQueries);
  }
  CHECK(names(ProjectOptions{{}, domain_queries(w.d)}) == kDomainQueries);
}

TEST_CASE("project options: horizon, max_steps, explain and queries", "[cli]") {
  pgtest::World w(pgtest::read_file(pgtest::repo_file("programs/shipreject.pg")));
  REQUIRE(w.ok());
  Reading r = read(w, "[horizon(20 + 10), max_steps(5), explain, query(painted), query(neg(fl))]");
  REQUIRE(r.ok);
  REQUIRE(r.po.lim.horizon);
  CHECK(*r.po.lim.horizon == Num(30));  // evaluated: 20 + 10
  REQUIRE(r.po.lim.max_steps);
  CHECK(*r.po.lim.max_steps == 5u);
  CHECK(r.po.lim.explain);
  // query(F) replaces the domain's queries: a query/2 name keeps its name, a formula is shown.
  CHECK(names(r.po) == std::vector<std::string>{"painted", "neg(fl)"});
  // A fluent by name is a formula too; a horizon equal to now is allowed.
  Reading f = read(w, "[query(fl), horizon(40)]", Num(40));
  REQUIRE(f.ok);
  CHECK(names(f.po) == std::vector<std::string>{"fl"});
  CHECK(*f.po.lim.horizon == Num(40));
  // The largest max_steps is 18 digits.
  Reading big = read(w, "[max_steps(999999999999999999)]");
  REQUIRE(big.ok);
  CHECK(*big.po.lim.max_steps == 999999999999999999ull);
}

TEST_CASE("project options: each bad option is an error that names it", "[cli]") {
  pgtest::World w(pgtest::read_file(pgtest::repo_file("programs/shipreject.pg")));
  REQUIRE(w.ok());
  auto bad = [&](const std::string& opts, Num now = Num(0)) {
    Reading r = read(w, opts, now);
    CHECK_FALSE(r.ok);
    return r.message;
  };
  CHECK(bad("horizon(30)") == "project(P, Options) needs a list of options, e.g. [horizon(30), query(fl)]");
  CHECK(bad("[bogus(1)]") ==
        "unknown option 'bogus/1' of project(P, Options): expected horizon(T), max_steps(N), query(F) or explain");
  CHECK(bad("[horizon]") ==
        "unknown option 'horizon' of project(P, Options): expected horizon(T), max_steps(N), query(F) or explain");
  CHECK(bad("[horizon(30), horizon(31)]") == "horizon(T) is given twice");
  CHECK(bad("[max_steps(1), max_steps(2)]") == "max_steps(N) is given twice");
  CHECK(bad("[horizon(30)]", Num(40)) ==
        "horizon(30) is earlier than the current time t=40 (the horizon is a time, not a duration)");
  CHECK(bad("[horizon(fl)]") == "horizon(T) needs a time, got 'false'");  // fl is false in the default state
  CHECK(bad("[max_steps(x)]") == "max_steps(N) needs a non-negative integer N");
  CHECK(bad("[max_steps(1.5)]") == "max_steps(N) needs a non-negative integer N");
  CHECK(bad("[max_steps(9999999999999999999)]") == "max_steps(N) needs a non-negative integer N");  // 19 digits
  CHECK(bad("[query(nosuch)]") == "query(F): 'nosuch' is neither a query/2 name nor a fluent");
}
