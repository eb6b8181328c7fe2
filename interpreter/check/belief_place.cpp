// Where bel/btest may appear: only where there is a belief state. A process
// model is the real world (the simulated world runs it; projection runs it
// in every hypothesised state), which has no beliefs; a poss/2 condition is
// evaluated in the world's state when the action is attempted. Both are
// errors at the bel/btest, found by walking the process models through the
// procedures they call (once each) and every poss/2 condition.
#include <set>

#include "check/passes.hpp"
#include "check/syntax_util.hpp"
#include "domain/clause_kinds.hpp"

namespace pg::check {

using syntax::SynKind;
using syntax::SynTerm;

namespace {

bool is_belief(const SynTerm& t) {
  return t.kind == SynKind::Compound &&
         ((t.name == "bel" && t.args.size() == 1) || (t.name == "btest" && t.args.size() == 2));
}

struct ModelWalk {
  const domain::Domain& d;
  support::Diagnostics& diags;
  std::string process;      // the process whose model is walked
  std::set<uint64_t> seen;  // procedures already walked

  void walk(const SynTerm& t, const std::string& via) {
    if (is_belief(t)) {
      diags.error(t.loc, "a process model may not use '" + t.name + "'" + via + ": the model of process '" + process +
                             "' is the real world, which has no belief state; test the fluent itself (?(F)), and "
                             "leave beliefs to the controller's plan");
      return;
    }
    for (auto& a : t.args) walk(a, via);
    if (t.kind != SynKind::Atom && t.kind != SynKind::Compound) return;
    const auto* p = d.proc(ast::sym(t.name), static_cast<uint32_t>(t.args.size()));
    if (p && p->syn && !p->from_stdlib && p->syn->args.size() == 2 && seen.insert(domain::sig(p->name, p->arity)).second)
      walk(p->syn->args[1], " (in procedure '" + domain::sig_text(p->name, p->arity) + "')");
  }
};

void poss_condition(const SynTerm& t, const std::string& action, support::Diagnostics& diags) {
  if (is_belief(t)) {
    diags.error(t.loc, "a poss/2 condition may not use '" + t.name + "': the precondition of '" + action +
                           "' is evaluated in the world's state, which has no belief state; write it on fluents, "
                           "and test the belief in the plan before the action (?(bel(F) >= P))");
    return;
  }
  for (auto& a : t.args) poss_condition(a, action, diags);
}

}  // namespace

void check_belief_places(const domain::Domain& d, support::Diagnostics& diags) {
  std::set<uint64_t> seen;  // a procedure two models call is reported once
  for (auto& cl : d.clauses) {
    if (cl->kind != SynKind::Compound || from_stdlib(*cl)) continue;
    auto kind = domain::clause_kind(cl->name, cl->args.size());
    if (kind == domain::ClauseKind::Process) {
      ModelWalk w{d, diags, text(cl->args[0]), std::move(seen)};
      w.walk(cl->args[1], "");
      seen = std::move(w.seen);
    } else if (kind == domain::ClauseKind::Poss) {
      const SynTerm& h = cl->args[0];
      std::string action = h.kind == SynKind::Compound ? domain::sig_text(ast::sym(h.name), static_cast<uint32_t>(h.args.size()))
                                                       : text(h);
      poss_condition(cl->args[1], action, diags);
    }
  }
}

}  // namespace pg::check
