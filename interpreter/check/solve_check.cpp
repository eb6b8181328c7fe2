// Where solve(P, H, U) and its choice points may appear (LANGUAGE.md §8): a
// choice point (ndet, pickBest) only inside a solve, reached through any
// procedures; no solve inside a solve; no bel/btest in the utility U. The walk
// follows procedure calls with the "inside a solve" flag, once per procedure
// and flag.
#include <set>
#include <utility>

#include "check/checker.hpp"

namespace pg::check {

using syntax::SynKind;
using syntax::SynTerm;

namespace {

bool is_choice(const SynTerm& t) {
  return t.kind == SynKind::Compound &&
         ((t.name == "ndet" && (t.args.size() == 1 || t.args.size() == 2)) || (t.name == "pickBest" && t.args.size() == 2));
}

bool is_solve(const SynTerm& t) { return t.kind == SynKind::Compound && t.name == "solve" && t.args.size() == 3; }

struct SolveWalk {
  const domain::Domain& d;
  support::Diagnostics& diags;
  std::set<std::pair<uint64_t, bool>> seen;  // (procedure, inside a solve) already walked
  bool world = false;  // walking a process model (the world, which makes no choices)

  void belief_free(const SynTerm& u) {
    if (u.kind == SynKind::Compound && ((u.name == "bel" && u.args.size() == 1) || (u.name == "btest" && u.args.size() == 2))) {
      diags.error(u.loc, "the utility of 'solve' may not use '" + u.name +
                             "': it is evaluated in each hypothesised world state, like a query");
      return;
    }
    for (auto& a : u.args) belief_free(a);
  }

  // Any term in program position or below it (arguments of calls may be programs).
  void walk(const SynTerm& t, bool inside, const std::string& via) {
    if (is_solve(t)) {
      if (world)
        diags.error(t.loc, "a process model may not use 'solve'" + via + ": only the controller decides choices");
      else if (inside)
        diags.error(t.loc, "'solve' may not nest: this solve is inside another one" + via);
      walk(t.args[0], true, via);
      walk(t.args[1], inside, via);
      belief_free(t.args[2]);
      return;
    }
    if (is_choice(t) && !inside)
      diags.error(t.loc, "the choice point '" + t.name + "' is outside 'solve'" + via +
                             ": choices are made only by solve(P, H, U)");
    for (auto& a : t.args) walk(a, inside, via);
    if (t.kind == SynKind::Atom || t.kind == SynKind::Compound) {
      const auto* p = d.proc(ast::sym(t.name), static_cast<uint32_t>(t.args.size()));
      if (p && p->syn && !p->from_stdlib && p->syn->args.size() == 2 &&
          seen.insert({domain::sig(p->name, p->arity), inside}).second)
        walk(p->syn->args[1], inside, " (in procedure '" + domain::sig_text(p->name, p->arity) + "')");
    }
  }
};

}  // namespace

void check_solve(const domain::Domain& d, const std::string& main, support::Diagnostics& diags) {
  SolveWalk w{d, diags, {}, false};
  if (const auto* p = d.proc(ast::sym(main), 0); p && p->syn && p->syn->args.size() == 2) {
    w.seen.insert({domain::sig(p->name, 0), false});
    w.walk(p->syn->args[1], false, "");
  }
  SolveWalk models{d, diags, {}, true};
  for (auto& cl : d.clauses)
    if (cl->kind == SynKind::Compound && cl->name == "process" && cl->args.size() == 2) models.walk(cl->args[1], false, "");
}

void check_solve_program(const domain::Domain& d, const SynTerm& t, support::Diagnostics& diags) {
  SolveWalk w{d, diags, {}, false};
  w.walk(t, false, "");
}

}  // namespace pg::check
