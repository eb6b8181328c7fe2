#include "projection/explain.hpp"

#include <algorithm>
#include <set>
#include <tuple>

#include "ast/printer.hpp"

namespace pg::projection {

using ast::Op;
using semantics::Engine;
using support::Rational;

bool ExplainKey::operator<(const ExplainKey& o) const {
  return std::tie(kind, loc.file, loc.line, loc.col, what, time) <
         std::tie(o.kind, o.loc.file, o.loc.line, o.loc.col, o.what, o.time);
}

bool WhyKey::operator<(const WhyKey& o) const {
  return std::tie(reg, process, status, detail) < std::tie(o.reg, o.process, o.status, o.detail);
}

template <class W>
void ExplainSums<W>::add(const ExplainSums& o) {
  for (auto& [k, w] : o.blocked) blocked[k] += w;
  for (auto& [k, w] : o.cut) cut[k] += w;
  for (auto& [k, w] : o.why) why[k] += w;
}

namespace {

// A place where a thread of the program is: a primitive program (a test, an
// action, ...) and what follows it in its sequences (a superset of what the
// thread may still do).
struct Leaf {
  T prog;
  std::vector<T> rest;
};

void leaves(Engine& e, T p, semantics::State s, std::vector<T>& rest, std::vector<Leaf>& out, int depth) {
  if (depth > 10000) return;
  switch (p->op) {
    case Op::Nil:
      return;
    case Op::Cons:
      if (e.final(p->arg(0), s)) {
        leaves(e, p->arg(1), s, rest, out, depth + 1);
      } else {
        rest.push_back(p->arg(1));
        leaves(e, p->arg(0), s, rest, out, depth + 1);
        rest.pop_back();
      }
      return;
    case Op::WithPol:
    case Op::Conc:
      for (int i = 0; i < 2; ++i)
        if (!e.final(p->arg(i), s)) leaves(e, p->arg(i), s, rest, out, depth + 1);
      return;
    case Op::User: case Op::Test: case Op::If: case Op::While: case Op::Prob: case Op::Let:
    case Op::Foreach: case Op::Print: case Op::Solve: case Op::Solving: case Op::Ndet:
    case Op::PickBest: case Op::True: case Op::False: case Op::And: case Op::Or: case Op::Neg:
    case Op::Implies: case Op::Equiv: case Op::Eq: case Op::Neq: case Op::Lt: case Op::Le:
    case Op::Gt: case Op::Ge: case Op::Some: case Op::All: case Op::Bel: case Op::BTest:
    case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Minus: case Op::Colon:
    case Op::Assign: case Op::Start: case Op::Reg: case Op::Send: case Op::Reply: case Op::TUpdate:
    case Op::TossHead: case Op::TossTail: case Op::SetF: case Op::ClipF: case Op::AssignF:
      out.push_back(Leaf{p, rest});
      return;
  }
}

bool in_stdlib(support::Loc l) {
  return l.known() && support::sources().get(l.file).name.rfind("<stdlib>/", 0) == 0;
}

bool mentions_reg(T t, T id) {
  if (t->op == Op::Reg && t->arity == 1 && (id == nullptr || t->arg(0) == id)) return true;
  for (T a : t->args())
    if (mentions_reg(a, id)) return true;
  return false;
}

// The kernel waiting for a fork request: not where a run is stuck.
bool kernel_idle(const Leaf& l) {
  return l.prog->op == Op::Test && in_stdlib(ast::loc_of(l.prog)) &&
         mentions_reg(l.prog, ast::atom(ast::names().fork));
}

// The ground register names a formula tests: reg(Id) with Id an atom.
void regs_of(T t, std::vector<T>& out) {
  if (t->op == Op::Reg && t->arity == 1 && t->arg(0)->is_atom()) {
    if (std::find(out.begin(), out.end(), t->arg(0)) == out.end()) out.push_back(t->arg(0));
    return;
  }
  for (T a : t->args()) regs_of(a, out);
}

// Whether program p (through the procedures it calls) contains reply(Id, _).
bool can_reply(const domain::Domain& d, T p, T id, std::set<uint64_t>& seen) {
  if (p->op == Op::Reply && p->arity == 2 && (p->arg(0) == id || p->arg(0)->is_var())) return true;
  if ((p->is_atom() || p->is_compound()) && p->op == Op::User) {
    if (const auto* pd = d.proc(p->name, p->arity))
      if (seen.insert(domain::sig(pd->name, pd->arity)).second && can_reply(d, pd->body, id, seen)) return true;
  }
  for (T a : p->args())
    if (can_reply(d, a, id, seen)) return true;
  return false;
}

bool thread_can_reply(const domain::Domain& d, const Leaf& l, T id) {
  std::set<uint64_t> seen;
  if (can_reply(d, l.prog, id, seen)) return true;
  for (T r : l.rest)
    if (can_reply(d, r, id, seen)) return true;
  return false;
}

// Where `t` is written: its occurrence in a procedure body (the main
// program's procedures are not known here, so the first in file order), or
// where the term was first read. A location belongs to an occurrence, and
// hash-consing keeps one node for equal terms, so the first reading may be
// a declaration (action(open)) rather than the program that runs it.
bool find_in(const syntax::SynTerm& s, T t, support::Loc& out, int depth) {
  if (depth > 200) return false;
  support::Diagnostics scratch;
  if (domain::lower(s, scratch) == t) {
    out = s.loc;
    return true;
  }
  for (auto& a : s.args)
    if (find_in(a, t, out, depth + 1)) return true;
  return false;
}

support::Loc occurrence_of(const domain::Domain& d, T t) {
  std::vector<const domain::ProcDecl*> ps;
  for (auto& [k, p] : d.procs)
    if (p.syn && !p.from_stdlib && p.syn->args.size() == 2) ps.push_back(&p);
  std::sort(ps.begin(), ps.end(), [](auto* a, auto* b) {
    return std::tie(a->loc.file, a->loc.line, a->loc.col) < std::tie(b->loc.file, b->loc.line, b->loc.col);
  });
  support::Loc l;
  for (auto* p : ps)
    if (find_in(p->syn->args[1], t, l, 0)) return l;
  return ast::loc_of(t);
}

support::Loc occurrence(const domain::Domain& d, T t, std::map<T, support::Loc>& cache) {
  auto it = cache.find(t);
  if (it != cache.end()) return it->second;
  return cache[t] = occurrence_of(d, t);
}

std::string where(const domain::Domain& d, T t, std::map<T, support::Loc>& cache) {
  support::Loc l = occurrence(d, t, cache);
  if (!l.known()) return "'" + ast::show(t) + "'";
  return "'" + ast::show(t) + "' (" + support::sources().get(l.file).name + ":" + std::to_string(l.line) + ":" +
         std::to_string(l.col) + ")";
}

}  // namespace

template <class W>
void explain_blocked(Engine& e, const Config& c, const W& w, ExplainSums<W>& out) {
  const domain::Domain& d = e.domain();
  std::vector<Leaf> ls;
  std::vector<T> rest;
  try {
    leaves(e, c.prog, c.s, rest, ls, 0);
  } catch (const semantics::RuntimeError&) {
    ls.clear();
  }
  std::vector<Leaf> active;
  for (auto& l : ls)
    if (!kernel_idle(l)) active.push_back(l);
  if (active.empty()) {  // nothing found to blame: name the remaining program
    out.blocked[ExplainKey{"other", ast::show(c.prog), occurrence(d, c.prog, out.locs), ""}] += w;
    return;
  }
  // A run counts once per line, even when two components wait at equal terms.
  std::set<ExplainKey> seen_keys;
  std::set<std::pair<ExplainKey, WhyKey>> seen_why;
  auto add_why = [&](const ExplainKey& k, WhyKey y) {
    if (seen_why.insert({k, y}).second) out.why[{k, std::move(y)}] += w;
  };
  for (size_t i = 0; i < active.size(); ++i) {
    T p = active[i].prog;
    ExplainKey k{"other", ast::show(p), occurrence(d, p, out.locs), ""};
    try {
      if (p->op == Op::Test) {
        if (e.holds(p->arg(0), c.s)) continue;  // not what waits
        k.kind = "test";
      } else if (e.is_action(p)) {
        if (e.poss(e.ground_action(p, c.s), c.s)) continue;
        k.kind = "action";
      }
    } catch (const semantics::RuntimeError&) {
    }
    if (!seen_keys.insert(k).second) continue;
    out.blocked[k] += w;
    if (k.kind != "test") continue;
    std::vector<T> ids;
    regs_of(p->arg(0), ids);
    for (T id : ids) {
      std::string reg = ast::show(id);
      std::vector<std::string> cands;
      for (auto& pr : d.processes) {
        std::set<uint64_t> seen;
        if (can_reply(d, pr.model, id, seen)) cands.push_back(ast::show(pr.name));
      }
      if (cands.empty()) {
        add_why(k, WhyKey{reg, "", "no process replies", "no process model executes reply(" + reg + ", _)"});
        continue;
      }
      // A running thread that could still reply, but waits forever itself.
      const Leaf* runner = nullptr;
      for (size_t j = 0; j < active.size() && !runner; ++j)
        if (j != i && thread_can_reply(d, active[j], id)) runner = &active[j];
      if (runner) {
        std::string names;
        for (size_t j = 0; j < cands.size(); ++j) names += (j ? " or " : "") + cands[j];
        add_why(k, WhyKey{reg, names, "never replies",
                          "it is running but waits forever at " + where(d, runner->prog, out.locs) + " before reply(" +
                              reg + ", _)"});
        continue;
      }
      for (auto& cn : cands)
        add_why(k, WhyKey{reg, cn, "not running",
                          "it was never started (send(fork, " + cn + ")) or it ended without a reply to '" + reg +
                              "' that is still in the register"});
    }
  }
}

template <class W>
void explain_cut(Engine& e, const Config& c, bool horizon, const Num& time, const W& w, ExplainSums<W>& out) {
  std::vector<Leaf> ls;
  std::vector<T> rest;
  try {
    leaves(e, c.prog, c.s, rest, ls, 0);
  } catch (const semantics::RuntimeError&) {
    ls.clear();
  }
  std::string kind = horizon ? "horizon" : "max-steps";
  bool any = false;
  std::set<ExplainKey> seen;  // a run counts once per line
  for (auto& l : ls) {
    if (kernel_idle(l)) continue;
    any = true;
    ExplainKey k{kind, ast::show(l.prog), occurrence(e.domain(), l.prog, out.locs), time.to_string()};
    if (seen.insert(k).second) out.cut[k] += w;
  }
  if (!any) out.cut[ExplainKey{kind, ast::show(c.prog), occurrence(e.domain(), c.prog, out.locs), time.to_string()}] += w;
}

namespace {

template <class W>
bool mass_first(const W& a, const W& b) {
  return a > b;
}

bool loc_less(const support::Loc& a, const support::Loc& b) {
  return std::tie(a.file, a.line, a.col) < std::tie(b.file, b.line, b.col);
}

}  // namespace

template <class W>
Explanation explanation_of(const ExplainSums<W>& s, const W& total, bool exact) {
  Explanation r;
  auto build = [&](const std::map<ExplainKey, W>& m, std::vector<ExplainEntry>& outv) {
    std::vector<std::pair<ExplainKey, W>> v(m.begin(), m.end());
    std::stable_sort(v.begin(), v.end(), [](auto& a, auto& b) {
      if (a.second != b.second) return mass_first(a.second, b.second);
      if (loc_less(a.first.loc, b.first.loc) || loc_less(b.first.loc, a.first.loc)) return loc_less(a.first.loc, b.first.loc);
      return a.first < b.first;
    });
    for (auto& [k, w] : v) {
      ExplainEntry en;
      en.key = k;
      W p = w / total;
      en.mass = support::to_double(p);
      if (exact) en.exact = support::exact_text(p);
      for (auto it = s.why.lower_bound({k, WhyKey{}}); it != s.why.end() && !(k < it->first.first) &&
                                                        !(it->first.first < k);
           ++it) {
        WhyReport wr;
        wr.key = it->first.second;
        W q = it->second / total;
        wr.mass = support::to_double(q);
        if (exact) wr.exact = support::exact_text(q);
        en.why.push_back(wr);
      }
      outv.push_back(std::move(en));
    }
  };
  build(s.blocked, r.blocked);
  build(s.cut, r.cut);
  return r;
}

template struct ExplainSums<double>;
template struct ExplainSums<Rational>;
template void explain_blocked<double>(Engine&, const Config&, const double&, ExplainSums<double>&);
template void explain_blocked<Rational>(Engine&, const Config&, const Rational&, ExplainSums<Rational>&);
template void explain_cut<double>(Engine&, const Config&, bool, const Num&, const double&, ExplainSums<double>&);
template void explain_cut<Rational>(Engine&, const Config&, bool, const Num&, const Rational&, ExplainSums<Rational>&);
template Explanation explanation_of<double>(const ExplainSums<double>&, const double&, bool);
template Explanation explanation_of<Rational>(const ExplainSums<Rational>&, const Rational&, bool);

}  // namespace pg::projection
