#include "cli/repl_model_change.hpp"

#include <set>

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
  const std::string& k = c.name;
  if (k == "query" || k == "observable") return "";
  if (k == "proc" && !c.args.empty()) {
    const SynTerm& h = c.args[0];
    uint32_t n = h.kind == SynKind::Compound ? static_cast<uint32_t>(h.args.size()) : 0;
    std::string text = "procedure '" + h.name + "/" + std::to_string(n) + "'";
    uint64_t s = domain::sig(ast::sym(h.name), n);
    if (model_procs(before).count(s) || model_procs(after).count(s)) return text + " is part of the process models";
    return "";
  }
  if (c.kind == SynKind::Compound && !c.args.empty()) {
    const SynTerm& a = c.args[0];
    std::string what = a.kind == SynKind::Compound ? a.name + "/" + std::to_string(a.args.size()) : a.name;
    if (k == "fluent" || k == "action") return k + " '" + (a.kind == SynKind::Atom ? a.name + "/0" : what) + "' changes the model";
    if (k == "poss") return "a precondition changes the model";
    if (k == "initially" || k == "initial_belief") return "the initial belief changes";
    if (k == "process") return "process '" + a.name + "' changes the process models";
    if (k == "domain") return "domain '" + a.name + "' changes the model";
    if (k == "include") return "an included file may change the model";
  }
  return "'" + k + "' changes the model";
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
