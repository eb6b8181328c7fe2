// The REPL's clause bookkeeping (cli/repl_clauses.hpp) and which typed-in
// declarations reset the belief (cli/repl_model_change.hpp). The expected
// texts are the REPL's messages of CLI.md and docs/repl.md, written out by
// hand from the clause: "defined" for a name the domain did not have,
// "redefined" for one it had, "added" for additive clauses; a change resets
// the belief exactly when the model the belief was computed with (the kernel,
// the process models, the initial_belief programs and what they call) could
// differ.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "../support/test_helpers.hpp"
#include "cli/repl_clauses.hpp"
#include "cli/repl_model_change.hpp"

using namespace pg::cli::repl;
using pg::syntax::SynTerm;

namespace {

SynTerm clause(const std::string& text) {
  pg::support::Diagnostics diags;
  uint32_t id = pg::support::sources().add("clause.pg", "", text);
  SynTerm st;
  REQUIRE(pg::syntax::parse_term(id, st, diags));
  return st;
}

// The record and message of one clause typed into a session whose domain is `current`.
std::string message_for(const std::string& text, const pg::domain::Domain& current,
                        const std::vector<std::string>& redefined = {}) {
  SynTerm c = clause(text);
  auto k = clause_kind(c);
  REQUIRE(k);
  std::vector<Declared> ds{declared(c, *k)};
  mark_domain_redefinitions(ds, current);
  return declared_message(ds[0], redefined);
}

// A process model that calls `helper`; `plan` is a procedure nothing of the model reaches.
const char* kModel =
    "fluent(f).\n"
    "action(a).\n"
    "domain(w, [w1, w2]).\n"
    "proc(helper, [waitTime(1), set(f)]).\n"
    "proc(sensorProc, [helper, reply(sensor, ok)]).\n"
    "process(sensor, sensorProc).\n"
    "proc(plan, [send(fork, sensor)]).\n";

}  // namespace

TEST_CASE("clause_kind knows the declarations by name and arity", "[cli]") {
  CHECK(clause_kind(clause("proc(p, nil)")) == ClauseKind::Proc);
  CHECK(clause_kind(clause("fluent(f)")) == ClauseKind::Fluent);
  CHECK(clause_kind(clause("fluent(f, bool)")) == ClauseKind::Fluent);
  CHECK(clause_kind(clause("action(a, [])")) == ClauseKind::Action);
  CHECK(clause_kind(clause("initial_belief(nil)")) == ClauseKind::InitialBelief);
  CHECK(clause_kind(clause("include('x.pg')")) == ClauseKind::Include);
  CHECK_FALSE(clause_kind(clause("fluent(f, bool, x)")));  // no fluent/3
  CHECK_FALSE(clause_kind(clause("proc(p)")));             // no proc/1
  CHECK_FALSE(clause_kind(clause("belief")));              // a command, an atom
  CHECK_FALSE(clause_kind(clause("bel(f)")));
}

TEST_CASE("clause_kind is the loader's table; only param/2 cannot be typed", "[cli]") {
  // param(x, 3) is a declaration (LANGUAGE.md §2) the REPL refuses with a reason.
  REQUIRE(clause_kind(clause("param(x, 3)")) == ClauseKind::Param);
  CHECK_FALSE(not_typable(ClauseKind::Param).empty());
  // Every kind of domain/clause_kinds.hpp is recognised by its name at its arities.
  for (const auto& info : pg::domain::kClauseKinds) {
    for (uint32_t n = info.min_arity; n <= info.max_arity; ++n) {
      std::string text = std::string(info.name) + "(";
      for (uint32_t i = 0; i < n; ++i) text += i ? ", x" : "x";
      text += ")";
      CAPTURE(text);
      CHECK(clause_kind(clause(text)) == info.kind);
    }
    if (info.kind != ClauseKind::Param) CHECK(not_typable(info.kind).empty());
  }
}

TEST_CASE("defines: naming declarations define, the others add", "[cli]") {
  for (ClauseKind k : {ClauseKind::Domain, ClauseKind::Fluent, ClauseKind::Action, ClauseKind::Proc,
                       ClauseKind::Process, ClauseKind::Query, ClauseKind::Param})
    CHECK(defines(k));
  for (ClauseKind k : {ClauseKind::Observable, ClauseKind::Poss, ClauseKind::Initially, ClauseKind::InitialBelief,
                       ClauseKind::Include})
    CHECK_FALSE(defines(k));
}

TEST_CASE("declared_message: defined, redefined and added declarations", "[cli]") {
  pgtest::World w(kModel);
  REQUIRE(w.ok());
  // New names are defined; the head's arity counts (p(X) is p/1).
  CHECK(message_for("proc(newPlan, nil)", w.d) == "defined procedure 'newPlan/0'");
  CHECK(message_for("proc(p(X), ?(X = 1))", w.d) == "defined procedure 'p/1'");
  CHECK(message_for("fluent(loc(w), [here, there])", w.d) == "defined fluent 'loc/1'");
  CHECK(message_for("query(q, f)", w.d) == "defined query 'q'");
  CHECK(message_for("process(other, nil)", w.d) == "defined process 'other'");
  // A name the loader reports as redefined.
  CHECK(message_for("proc(helper, nil)", w.d, {"procedure 'helper/0'"}) == "redefined procedure 'helper/0'");
  CHECK(message_for("action(a)", w.d, {"action 'a/0'"}) == "redefined action 'a/0'");
  // The loader replaces domains silently: the session's domain decides.
  CHECK(message_for("domain(w, [w1])", w.d) == "redefined domain 'w'");
  CHECK(message_for("domain(v, [v1])", w.d) == "defined domain 'v'");
  // Additive clauses are added, even when the loader names them.
  CHECK(message_for("poss(a, f)", w.d) == "added a precondition of 'a/0'");
  CHECK(message_for("initially(f, true)", w.d) == "added an initial value of 'f'");
  CHECK(message_for("observable(f)", w.d) == "added observable 'f'");
  CHECK(message_for("initial_belief(nil)", w.d) == "added an initial belief");
  CHECK(message_for("include('more.pg')", w.d) == "added included 'more.pg'");
}

TEST_CASE("model_change: adding a plan, a query or an observable keeps the belief", "[cli]") {
  pgtest::World before(kModel);
  pgtest::World after(std::string(kModel) + "proc(plan2, [plan, a]).\nquery(q, f).\nobservable(f).\n");
  REQUIRE(before.ok());
  REQUIRE(after.ok());
  CHECK(model_change(before.d, after.d, clause("proc(plan2, [plan, a])")) == "");
  CHECK(model_change(before.d, after.d, clause("query(q, f)")) == "");
  CHECK(model_change(before.d, after.d, clause("observable(f)")) == "");
  // Replacing the plan: nothing of the model reaches it either.
  CHECK(model_change(before.d, after.d, clause("proc(plan, nil)")) == "");
}

TEST_CASE("model_change: replacing, adding or retracting a procedure of the process models", "[cli]") {
  pgtest::World with(kModel);
  REQUIRE(with.ok());
  // Replaced: helper is reached from sensorProc in both domains.
  pgtest::World replaced(std::string(kModel) + "proc(helper, [waitTime(2), set(f)]).\n");
  CHECK(model_change(with.d, replaced.d, clause("proc(helper, [waitTime(2), set(f)])")) ==
        "procedure 'helper/0' is part of the process models");
  // Retracted (as :reload drops a clause typed in): reached only in the domain before.
  pgtest::World extra(std::string(kModel) + "proc(sensorProc, [extra, reply(sensor, ok)]).\nproc(extra, nil).\n");
  CHECK(model_change(extra.d, with.d, clause("proc(extra, nil)")) ==
        "procedure 'extra/0' is part of the process models");
  // Added: a procedure the model calls that was not defined before is reached only after.
  pgtest::World calls(std::string(kModel) + "proc(sensorProc, [later, reply(sensor, ok)]).\n");
  pgtest::World defined(std::string(kModel) + "proc(sensorProc, [later, reply(sensor, ok)]).\nproc(later, nil).\n");
  CHECK(model_change(calls.d, defined.d, clause("proc(later, nil)")) ==
        "procedure 'later/0' is part of the process models");
  // The kernel itself is part of the model.
  CHECK(model_change(with.d, with.d, clause("proc(kernelProc, nil)")) ==
        "procedure 'kernelProc/0' is part of the process models");
}

TEST_CASE("model_change: every other declaration changes the model, with its reason", "[cli]") {
  pgtest::World w(kModel);
  REQUIRE(w.ok());
  auto why = [&](const std::string& text) { return model_change(w.d, w.d, clause(text)); };
  CHECK(why("fluent(g)") == "fluent 'g/0' changes the model");
  CHECK(why("fluent(loc(w), [here, there])") == "fluent 'loc/1' changes the model");
  CHECK(why("action(b, [])") == "action 'b/0' changes the model");
  CHECK(why("poss(a, f)") == "a precondition changes the model");
  CHECK(why("initially(f, true)") == "the initial belief changes");
  CHECK(why("initial_belief(nil)") == "the initial belief changes");
  CHECK(why("process(other, nil)") == "process 'other' changes the process models");
  CHECK(why("domain(w, [w1])") == "domain 'w' changes the model");
  CHECK(why("include('more.pg')") == "an included file may change the model");
  CHECK(why("param(x, 3)") == "'param' changes the model");  // a clause of a loaded file
}

TEST_CASE("model_change of several clauses: the first reason", "[cli]") {
  pgtest::World w(kModel);
  REQUIRE(w.ok());
  std::vector<SynTerm> cl{clause("query(q, f)"), clause("proc(plan3, nil)"), clause("fluent(g)"), clause("poss(a, f)")};
  std::vector<const SynTerm*> ptrs;
  for (auto& c : cl) ptrs.push_back(&c);
  CHECK(model_change(w.d, w.d, ptrs) == "fluent 'g/0' changes the model");
  ptrs.resize(2);
  CHECK(model_change(w.d, w.d, ptrs) == "");
}
