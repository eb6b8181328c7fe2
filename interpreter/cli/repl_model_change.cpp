#include "cli/repl_model_change.hpp"

#include <optional>
#include <set>

#include "cli/repl_clauses.hpp"

namespace pg::cli::repl {

using ast::Op;
using ast::T;
using syntax::SynKind;
using syntax::SynTerm;

namespace {

// Adds every procedure that program/formula t calls (transitively) to `seen`.
void reach(const domain::Domain& d, T t, std::set<uint64_t>& seen) {
  if (!t) return;
  if ((t->is_atom() || t->is_compound()) && t->op == Op::User) {
    const domain::ProcDecl* p = d.proc(t->name, t->arity);
    if (p && seen.insert(domain::sig(p->name, p->arity)).second) reach(d, p->body, seen);
  }
  for (T a : t->args()) reach(d, a, seen);
}

// The procedures the model of the belief state runs: the kernel (which starts
// the processes), every process model and every initial_belief program.
std::set<uint64_t> model_procs(const domain::Domain& d) {
  std::set<uint64_t> seen;
  reach(d, ast::atom(ast::names().kernel), seen);
  for (auto& p : d.processes) reach(d, p.model, seen);
  for (auto& [prog, loc] : d.initial_beliefs) reach(d, prog, seen);
  return seen;
}

}  // namespace

std::string model_change(const domain::Domain& before, const domain::Domain& after, const SynTerm& c) {
  std::optional<ClauseKind> k = clause_kind(c);
  if (!k) return "'" + c.name + "' changes the model";  // not a declaration (a file's loader refuses it)
  const SynTerm& a = c.args[0];
  switch (*k) {
    case ClauseKind::Query:
    case ClauseKind::Observable:
      return "";
    case ClauseKind::Proc: {
      uint32_t n = a.kind == SynKind::Compound ? static_cast<uint32_t>(a.args.size()) : 0;
      uint64_t s = domain::sig(ast::sym(a.name), n);
      if (model_procs(before).count(s) || model_procs(after).count(s))
        return "procedure '" + head_sig(a) + "' is part of the process models";
      return "";
    }
    case ClauseKind::Fluent:
    case ClauseKind::Action:
      return c.name + " '" + (a.kind == SynKind::Compound || a.kind == SynKind::Atom ? head_sig(a) : a.name) +
             "' changes the model";
    case ClauseKind::Poss: return "a precondition changes the model";
    case ClauseKind::Initially:
    case ClauseKind::InitialBelief:
      return "the initial belief changes";
    case ClauseKind::Process: return "process '" + a.name + "' changes the process models";
    case ClauseKind::Domain: return "domain '" + a.name + "' changes the model";
    case ClauseKind::Include: return "an included file may change the model";
    case ClauseKind::Param: return "'" + c.name + "' changes the model";  // in a :load'ed file (repl_clauses.hpp)
  }
  return "";
}

std::string model_change(const domain::Domain& before, const domain::Domain& after,
                         const std::vector<const SynTerm*>& clauses) {
  for (const SynTerm* c : clauses) {
    std::string why = model_change(before, after, *c);
    if (!why.empty()) return why;
  }
  return "";
}

}  // namespace pg::cli::repl
