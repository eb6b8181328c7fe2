// The GOLOG_rp pass (the paper's §6): a belief-based program may test only
// observable fluents, constants and beliefs, and execute only actions that
// change observable fluents. It walks the program and, once each, the
// procedures it calls (the prelude's are trusted); inside bel/btest, in the
// utility of solve and in the arguments of calls and prints anything may be
// asked.
#include <set>

#include "check/passes.hpp"
#include "check/syntax_util.hpp"

namespace pg::check {

using domain::FluentDecl;
using syntax::SynKind;
using syntax::SynTerm;

namespace {

struct RpPass {
  const domain::Domain& d;
  std::string where;
  std::set<uint64_t> seen;  // procedures already walked
  std::vector<RpViolation> out;

  void violation(const SynTerm& t, std::string msg) { out.push_back({t.loc, std::move(msg)}); }

  // A value or formula: every fluent outside bel/btest must be observable.
  void tested(const SynTerm& t) {
    switch (t.kind) {
      case SynKind::Number:
      case SynKind::String:
      case SynKind::Var:
        return;
      case SynKind::List:
        for (auto& a : t.args) tested(a);
        return;
      case SynKind::Atom:
      case SynKind::Compound:
        break;
    }
    if ((t.name == "bel" && t.args.size() == 1) || (t.name == "btest" && t.args.size() == 2)) {
      for (size_t i = 1; i < t.args.size(); ++i) tested(t.args[i]);
      return;
    }
    const FluentDecl* f = fluent_of(d, t);
    if (f && !f->observable) {
      if (t.kind == SynKind::Atom)
        violation(t, "the " + where + " may test only observable fluents, constants and beliefs, but " + q(t.name) +
                         " is not observable (declare it with observable(" + t.name + ") if it is)");
      else
        violation(t, "the " + where + " may test only observable fluents, constants and beliefs, but " + q(text(t)) +
                         " is not observable");
    }
    for (auto& a : t.args) tested(a);
  }

  // The fluent set, clip or assign changes.
  void changed(const SynTerm& f) {
    const FluentDecl* fd = fluent_of(d, f);
    if (fd && !fd->observable)
      violation(f, "the " + where + " may execute only actions that change observable fluents, but " + q(text(f)) +
                       " is not observable");
  }

  // A declared action: its effects may change only observable fluents.
  void action(const SynTerm& at, const domain::ActionDecl& ad) {
    std::vector<const SynTerm*> stack;
    if (ad.syn && ad.syn->args.size() == 2) stack.push_back(&ad.syn->args[1]);
    while (!stack.empty()) {
      const SynTerm* e = stack.back();
      stack.pop_back();
      if (is_op(*e, ":=", 2)) {
        const FluentDecl* f = fluent_of(d, e->args[0]);
        if (f && !f->observable)
          violation(at, "the " + where + " may execute only actions that change observable fluents, but " +
                            q(text(at)) + " changes " + q(text(e->args[0])));
      } else {
        for (auto& a : e->args) stack.push_back(&a);
      }
    }
  }

  void procedure(const domain::ProcDecl& pd) {
    if (pd.from_stdlib || !pd.syn || pd.syn->args.size() != 2) return;
    if (!seen.insert(domain::sig(pd.name, pd.arity)).second) return;
    program(pd.syn->args[1]);
  }

  void program(const SynTerm& t) {
    switch (t.kind) {
      case SynKind::Var:
      case SynKind::Number:
      case SynKind::String:
        return;
      case SynKind::List:
        for (auto& a : t.args) program(a);
        return;
      case SynKind::Atom:
      case SynKind::Compound:
        break;
    }
    const std::string& n = t.name;
    size_t ar = t.args.size();
    if (is_nil(t)) return;
    if (n == "?" && ar == 1) return tested(t.args[0]);
    if ((n == "if" && (ar == 2 || ar == 3)) || (n == "while" && ar == 2)) {
      tested(t.args[0]);
      for (size_t i = 1; i < ar; ++i) program(t.args[i]);
      return;
    }
    if (n == "prob" && (ar == 2 || ar == 3)) {
      tested(t.args[0]);
      for (size_t i = 1; i < ar; ++i) program(t.args[i]);
      return;
    }
    if ((n == "withPol" || n == "conc") && ar == 2) {
      program(t.args[0]);
      program(t.args[1]);
      return;
    }
    if ((n == "let" || n == "foreach" || n == "pickBest") && ar == 2) {
      const SynTerm& b = t.args[0];
      if (b.args.size() == 2) tested(b.args[1]);
      program(t.args[1]);
      return;
    }
    if (n == "print" && ar == 1) return;
    if (n == "solve" && ar == 3) {  // U is evaluated in each hypothesised world state, like a query
      program(t.args[0]);
      tested(t.args[1]);
      return;
    }
    if (n == "ndet" && (ar == 1 || ar == 2)) {
      for (auto& a : ar == 1 ? t.args[0].args : t.args) program(a);
      return;
    }
    ast::Sym s = ast::sym(n);
    uint32_t a = static_cast<uint32_t>(ar);
    if (d.is_builtin_action(s, a)) {
      if (n == "set" || n == "clip") return changed(t.args[0]);
      if (n == "assign") {
        changed(t.args[0]);
        return tested(t.args[1]);
      }
      for (auto& x : t.args) tested(x);
      return;
    }
    if (const auto* ad = d.action(s, a)) {
      for (auto& x : t.args) tested(x);
      return action(t, *ad);
    }
    if (const auto* pd = d.proc(s, a)) procedure(*pd);
  }
};

}  // namespace

std::vector<RpViolation> rp_violations(const domain::Domain& d, const SynTerm& program, const std::string& where,
                                       const std::string& skip_proc) {
  RpPass p{d, where, {}, {}};
  if (!skip_proc.empty()) p.seen.insert(domain::sig(ast::sym(skip_proc), 0));
  p.program(program);
  return std::move(p.out);
}

}  // namespace pg::check
