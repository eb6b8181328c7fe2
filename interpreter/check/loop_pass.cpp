// Loops that can never wait (warnings): they run forever at one time point,
// which projection reports only when it meets them (or never, when every
// pass changes the state). Two shapes are certain from the syntax alone:
// - a procedure that calls itself on every path, with nothing before the
//   call that could wait (a test, waitTime, tUpdate, an action with a
//   poss/2 condition): proc(p, [inc, p]);
// - while(C, B) with C always true and a body B that can neither finish
//   (Final) nor wait: while(true, inc).
// Anything the analysis does not know (conc, withPol, solve, variables)
// counts as "may wait", so a warning is never a guess.
#include <map>
#include <set>

#include "check/passes.hpp"
#include "check/syntax_util.hpp"
#include "domain/clause_kinds.hpp"

namespace pg::check {

using syntax::SynKind;
using syntax::SynTerm;

namespace {

// How a program reaches a call of the procedure under study: on every path
// with nothing that can wait before it (Self), on no path and never waiting
// (Pass), or otherwise (Stop).
enum class Reach { Self, Pass, Stop };

Reach both(Reach a, Reach b) { return a == b ? a : Reach::Stop; }

// A call of a user procedure: its declaration when it has a body.
const domain::ProcDecl* callee(const domain::Domain& d, const SynTerm& t) {
  if (t.kind != SynKind::Atom && t.kind != SynKind::Compound) return nullptr;
  const auto* p = d.proc(ast::sym(t.name), static_cast<uint32_t>(t.args.size()));
  return p && p->syn && p->syn->args.size() == 2 ? p : nullptr;
}

// Whether an action may have to wait: tUpdate passes time; an action with a
// poss/2 condition waits until it is possible.
bool action_may_wait(const domain::Domain& d, const SynTerm& t) {
  ast::Sym s = ast::sym(t.name);
  uint32_t a = static_cast<uint32_t>(t.args.size());
  if (d.is_builtin_action(s, a)) return t.name == "tUpdate";
  return d.poss.count(domain::sig(s, a)) > 0;
}

bool is_action(const domain::Domain& d, const SynTerm& t) {
  if (t.kind != SynKind::Atom && t.kind != SynKind::Compound) return false;
  ast::Sym s = ast::sym(t.name);
  uint32_t a = static_cast<uint32_t>(t.args.size());
  return d.is_builtin_action(s, a) || d.action(s, a);
}

// The options of ndet([P1, ..., Pn]) or ndet(P1, P2).
const std::vector<SynTerm>* ndet_options(const SynTerm& t) {
  if (t.kind != SynKind::Compound || t.name != "ndet") return nullptr;
  if (t.args.size() == 2) return &t.args;
  if (t.args.size() == 1 && t.args[0].kind == SynKind::List && !t.args[0].args.empty()) return &t.args[0].args;
  return nullptr;
}

struct Recursion {
  const domain::Domain& d;
  uint64_t target;
  std::map<uint64_t, Reach> memo;  // other procedures (Stop while being walked)

  Reach reach(const SynTerm& t) {
    if (t.kind == SynKind::List) {
      for (auto& a : t.args)
        if (Reach r = reach(a); r != Reach::Pass) return r;
      return Reach::Pass;
    }
    if (t.kind != SynKind::Atom && t.kind != SynKind::Compound) return Reach::Stop;
    if (is_nil(t) || is_op(t, "print", 1)) return Reach::Pass;
    size_t ar = t.args.size();
    if ((t.name == "if" || t.name == "prob") && (ar == 2 || ar == 3))
      return both(reach(t.args[1]), ar == 3 ? reach(t.args[2]) : Reach::Pass);
    if (const auto* opts = ndet_options(t)) {
      Reach r = reach((*opts)[0]);
      for (auto& o : *opts) r = both(r, reach(o));
      return r;
    }
    if (is_action(d, t)) return action_may_wait(d, t) ? Reach::Stop : Reach::Pass;
    const auto* p = callee(d, t);
    if (!p) return Reach::Stop;  // a test, a loop, a concurrent program, ...
    uint64_t k = domain::sig(p->name, p->arity);
    if (k == target) return Reach::Self;
    if (auto it = memo.find(k); it != memo.end()) return it->second;
    memo[k] = Reach::Stop;
    Reach r = reach(p->syn->args[1]);
    memo[k] = r;
    return r;
  }
};

struct WhileBody {
  const domain::Domain& d;
  std::set<uint64_t> seen_final, seen_wait;  // procedures entered (a revisit adds nothing)

  // Final(t) is false in every state.
  bool never_final(const SynTerm& t) {
    if (t.kind == SynKind::List) {
      for (auto& a : t.args)
        if (never_final(a)) return true;
      return false;
    }
    if (t.kind != SynKind::Atom && t.kind != SynKind::Compound) return false;
    size_t ar = t.args.size();
    if (is_op(t, "?", 1) || (t.name == "prob" && (ar == 2 || ar == 3)) || ndet_options(t) || is_op(t, "pickBest", 2))
      return true;
    if (t.name == "if" && (ar == 2 || ar == 3)) return ar == 3 && never_final(t.args[1]) && never_final(t.args[2]);
    if (is_op(t, "let", 2)) return never_final(t.args[1]);
    if (is_op(t, "conc", 2)) return never_final(t.args[0]) || never_final(t.args[1]);
    if (is_op(t, "withPol", 2)) return never_final(t.args[1]);
    if (is_action(d, t)) return true;
    const auto* p = callee(d, t);
    if (!p || !seen_final.insert(domain::sig(p->name, p->arity)).second) return false;
    return never_final(p->syn->args[1]);
  }

  // t may wait somewhere (unknown constructs may).
  bool may_wait(const SynTerm& t) {
    if (t.kind == SynKind::List) {
      for (auto& a : t.args)
        if (may_wait(a)) return true;
      return false;
    }
    if (t.kind != SynKind::Atom && t.kind != SynKind::Compound) return true;
    if (is_nil(t) || is_op(t, "print", 1)) return false;
    size_t ar = t.args.size();
    if ((t.name == "if" || t.name == "prob") && (ar == 2 || ar == 3))
      return may_wait(t.args[1]) || (ar == 3 && may_wait(t.args[2]));
    if (is_op(t, "while", 2) || is_op(t, "let", 2) || is_op(t, "foreach", 2)) return may_wait(t.args[1]);
    if (const auto* opts = ndet_options(t)) {
      for (auto& o : *opts)
        if (may_wait(o)) return true;
      return false;
    }
    if (is_action(d, t)) return action_may_wait(d, t);
    const auto* p = callee(d, t);
    if (!p) return true;  // a test, a concurrent program, ...
    if (!seen_wait.insert(domain::sig(p->name, p->arity)).second) return false;
    return may_wait(p->syn->args[1]);
  }
};

// A condition that holds in every state: true, and connectives and numeric
// comparisons of constants.
std::optional<bool> constant_truth(const SynTerm& c) {
  if (c.kind == SynKind::Atom && (c.name == "true" || c.name == "false")) return c.name == "true";
  if (c.kind != SynKind::Compound) return std::nullopt;
  size_t ar = c.args.size();
  if ((c.name == "neg" || c.name == "not") && ar == 1) {
    auto v = constant_truth(c.args[0]);
    return v ? std::optional<bool>(!*v) : std::nullopt;
  }
  if ((c.name == "&" || c.name == "v") && ar == 2) {
    auto a = constant_truth(c.args[0]), b = constant_truth(c.args[1]);
    if (!a || !b) return std::nullopt;
    return c.name == "&" ? *a && *b : *a || *b;
  }
  auto x = ar == 2 ? const_number(c.args[0]) : std::nullopt, y = ar == 2 ? const_number(c.args[1]) : std::nullopt;
  if (!x || !y) return std::nullopt;
  if (c.name == "=") return *x == *y;
  if (c.name == "\\=" || c.name == "!=") return !(*x == *y);
  if (c.name == "<") return *x < *y;
  if (c.name == "=<" || c.name == "<=") return *x <= *y;
  if (c.name == ">") return *y < *x;
  if (c.name == ">=") return *y <= *x;
  return std::nullopt;
}

void find_whiles(const domain::Domain& d, const SynTerm& t, support::Diagnostics& diags) {
  if (is_op(t, "while", 2) && constant_truth(t.args[0]).value_or(false)) {
    WhileBody w{d, {}, {}};
    if (w.never_final(t.args[1]) && !w.may_wait(t.args[1]))
      diags.warning(t.loc, "this while loop never waits: its condition is always true and its body has no test and "
                           "no waitTime, so it loops forever at one time point (--max-steps N cuts such runs)");
  }
  for (auto& a : t.args) find_whiles(d, a, diags);
}

// Adds the procedures `t` calls, transitively, to `reached`.
void reach_calls(const domain::Domain& d, const SynTerm& t, std::set<uint64_t>& reached) {
  for (auto& a : t.args) reach_calls(d, a, reached);
  const auto* p = callee(d, t);
  if (p && reached.insert(domain::sig(p->name, p->arity)).second) reach_calls(d, p->syn->args[1], reached);
}

}  // namespace

void check_loops(const domain::Domain& d, const std::string& main, support::Diagnostics& diags) {
  std::set<uint64_t> reached;
  if (!main.empty()) {
    if (const auto* p = d.proc(ast::sym(main), 0); p && p->syn && p->syn->args.size() == 2) {
      reached.insert(domain::sig(p->name, 0));
      reach_calls(d, p->syn->args[1], reached);
    }
    for (auto& cl : d.clauses) {
      if (cl->kind != SynKind::Compound || from_stdlib(*cl)) continue;
      auto kind = domain::clause_kind(cl->name, cl->args.size());
      if (kind == domain::ClauseKind::Process) reach_calls(d, cl->args[1], reached);
      if (kind == domain::ClauseKind::InitialBelief) reach_calls(d, cl->args[0], reached);
    }
  }
  for (auto& cl : d.clauses) {
    if (cl->kind != SynKind::Compound || from_stdlib(*cl)) continue;
    auto kind = domain::clause_kind(cl->name, cl->args.size());
    if (kind == domain::ClauseKind::Proc) {
      const SynTerm& head = cl->args[0];
      const auto* p = callee(d, head);
      if (!p || p->syn != cl.get() || (!main.empty() && !reached.count(domain::sig(p->name, p->arity)))) continue;
      Recursion r{d, domain::sig(p->name, p->arity), {}};
      if (r.reach(cl->args[1]) == Reach::Self)
        diags.warning(head.loc, "procedure " + q(domain::sig_text(p->name, p->arity)) +
                                    " calls itself on every path with no test or waitTime before the call, so it "
                                    "recurses forever at one time point (--max-steps N cuts such runs)");
      find_whiles(d, cl->args[1], diags);
    } else if (kind == domain::ClauseKind::Process) {
      find_whiles(d, cl->args[1], diags);
    } else if (kind == domain::ClauseKind::InitialBelief) {
      find_whiles(d, cl->args[0], diags);
    }
  }
}

}  // namespace pg::check
