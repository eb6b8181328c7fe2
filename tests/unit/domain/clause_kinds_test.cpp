// Unit tests of domain/clause_kinds: the table of clause kinds the loader,
// the checker and the REPL share.
#include <catch2/catch.hpp>

#include "../support/test_helpers.hpp"
#include "domain/clause_kinds.hpp"

using pg::domain::clause_kind;
using pg::domain::clause_kind_info;
using pg::domain::clause_kind_list;
using pg::domain::ClauseKind;
using pg::domain::kClauseKinds;

TEST_CASE("clause_kind: names with their arities", "[domain][clause_kinds]") {
  CHECK(clause_kind("fluent", 1) == ClauseKind::Fluent);
  CHECK(clause_kind("fluent", 2) == ClauseKind::Fluent);
  CHECK_FALSE(clause_kind("fluent", 3));
  CHECK(clause_kind("action", 1) == ClauseKind::Action);
  CHECK(clause_kind("poss", 2) == ClauseKind::Poss);
  CHECK_FALSE(clause_kind("poss", 1));
  CHECK(clause_kind("proc", 2) == ClauseKind::Proc);
  CHECK(clause_kind("initially", 2) == ClauseKind::Initially);
  CHECK(clause_kind("initial_belief", 1) == ClauseKind::InitialBelief);
  CHECK(clause_kind("process", 2) == ClauseKind::Process);
  CHECK(clause_kind("query", 2) == ClauseKind::Query);
  CHECK(clause_kind("param", 2) == ClauseKind::Param);
  CHECK(clause_kind("include", 1) == ClauseKind::Include);
  CHECK(clause_kind("domain", 2) == ClauseKind::Domain);
  CHECK(clause_kind("observable", 1) == ClauseKind::Observable);
  CHECK_FALSE(clause_kind("procedure", 2));
}

TEST_CASE("clause kinds: one entry per kind, found by its own name", "[domain][clause_kinds]") {
  for (auto& k : kClauseKinds) {
    CHECK(clause_kind(k.name, k.min_arity) == k.kind);
    CHECK(clause_kind(k.name, k.max_arity) == k.kind);
    CHECK(clause_kind_info(k.kind).name == k.name);
  }
  CHECK_FALSE(clause_kind_info(ClauseKind::InitialBelief).names_first);
  CHECK(clause_kind_info(ClauseKind::Query).names_first);
  CHECK(clause_kind_list() ==
        "domain, fluent, observable, action, poss, initially, initial_belief, proc, process, query, param or include");
}

TEST_CASE("the loader names every clause kind in its message for an unknown clause", "[domain][clause_kinds]") {
  pgtest::World w("procedure(main, nil).");
  REQUIRE(w.diags.has_errors());
  CHECK(w.diags.all()[0].message ==
        "unknown clause 'procedure/2': expected domain, fluent, observable, action, poss, initially, initial_belief, "
        "proc, process, query, param or include");
}
