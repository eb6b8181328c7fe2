#include "projection/partition.hpp"

#include "projection/collection.hpp"

#include <chrono>
#include <map>

namespace pg::projection {


namespace {

// Adds the fluent that `f` names to `out`; false when `f` is not a fluent
// term with a fixed name (a variable, or anything computed at run time).
bool add_changed(T f, std::unordered_set<uint64_t>& out) {
  if (!f->is_atom() && !f->is_compound()) return false;
  out.insert(domain::sig(f->name, f->arity));
  return true;
}

// Records every fluent that a term mentioned in the domain can change
// (looking at all its subterms: an effect or a built-in action can sit
// anywhere, even as an argument passed to a procedure).
bool scan(T root, std::unordered_set<uint64_t>& out, std::unordered_set<T>& seen) {
  std::vector<T> stack{root};
  while (!stack.empty()) {
    T t = stack.back();
    stack.pop_back();
    if (!t->is_compound() || !seen.insert(t).second) continue;
    ast::Op op = t->op;
    if (op == ast::Op::Assign || op == ast::Op::SetF || op == ast::Op::ClipF || op == ast::Op::AssignF) {
      if (t->arity >= 1 && !add_changed(t->arg(0), out)) return false;
    } else if (op == ast::Op::Send || op == ast::Op::Reply) {
      out.insert(domain::sig(ast::names().reg, 1));
    }
    for (size_t i = 0; i < t->arity; ++i) stack.push_back(t->arg(i));
  }
  return true;
}

}  // namespace

std::optional<std::unordered_set<uint64_t>> changing_fluents(const domain::Domain& d) {
  std::unordered_set<uint64_t> out;
  std::unordered_set<T> seen;
  out.insert(domain::sig(ast::names().reg, 1));
  for (auto& [k, a] : d.actions)
    if (a.effects && !scan(a.effects, out, seen)) return std::nullopt;
  for (auto& [k, p] : d.procs)
    if (p.body && !scan(p.body, out, seen)) return std::nullopt;
  for (auto& p : d.processes)
    if (!scan(p.model, out, seen)) return std::nullopt;
  for (auto& in : d.inits)  // a value could be a program term handed to a procedure
    for (auto& [w, v] : in.dist)
      if (!scan(v, out, seen)) return std::nullopt;
  return out;
}

std::vector<std::vector<size_t>> never_meeting_classes(const domain::Domain& d,
                                                       const std::vector<std::pair<Num, State>>& init) {
  std::vector<std::vector<size_t>> classes;
  auto changing = changing_fluents(d);
  if (!changing || init.size() < 2) {
    classes.emplace_back();
    for (size_t i = 0; i < init.size(); ++i) classes.back().push_back(i);
    return classes;
  }
  // The fixed part of a state: its (interned) values of the fluents that never
  // change, in the state's key order. Equal parts are equal vectors.
  std::map<std::vector<std::pair<T, T>>, size_t> index;
  for (size_t i = 0; i < init.size(); ++i) {
    std::vector<std::pair<T, T>> fixed;
    for (auto& kv : init[i].second->kv())
      if (!changing->count(domain::sig(kv.first->name, kv.first->arity))) fixed.push_back(kv);
    auto [it, fresh] = index.emplace(std::move(fixed), classes.size());
    if (fresh) classes.emplace_back();
    classes[it->second].push_back(i);
  }
  return classes;
}

template <class W>
Report project_exact_by_class(const domain::Domain& d, const std::vector<std::pair<Num, State>>& init,
                              const std::vector<std::vector<size_t>>& classes, T prog, const Limits& lim,
                              const std::vector<QuerySpec>& qs, bool exact) {
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Sums<W>> parts;
  parts.reserve(classes.size());
  // One engine, one relative stepper and one collection for every class: the
  // stepper's caches carry over from class to class (its footprints above
  // all: a resolution that does not read the fluents telling two classes
  // apart answers both, docs/architecture.md "Footprints"), and what a class
  // leaves behind is collected before the next one, as its time points are
  // within it. Only the sums leave a class.
  semantics::Engine e(d);
  PlainStepper st(e, true);
  Collection gc(st.collectable(), lim.collect_min, st);
  for (auto& members : classes) {
    std::vector<Start> starts;
    starts.reserve(members.size());
    for (size_t i : members) starts.push_back(Start{init[i].first, Config{prog, init[i].second, nullptr, 0}});
    {
      Outcome<W> o = project_exact<W>(st, starts, lim, gc.on() ? &gc : nullptr);
      Sums<W> part = query_sums<W>(e, o, qs, nullptr);
      if (part.error) return failed_report(*part.error);  // the first class's error ends the projection
      parts.push_back(std::move(part));
    }
    if (gc.due(0)) gc.sweep(st);  // the class's ends are gone: no roots but the stepper's caches
  }
  Report r = report_from_sums<W>(d, parts, qs, exact);
  r.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.stats.peak_rss_kb = peak_rss_kb();
  return r;
}

template Report project_exact_by_class<double>(const domain::Domain&, const std::vector<std::pair<Num, State>>&,
                                               const std::vector<std::vector<size_t>>&, T, const Limits&,
                                               const std::vector<QuerySpec>&, bool);
template Report project_exact_by_class<support::Rational>(const domain::Domain&,
                                                          const std::vector<std::pair<Num, State>>&,
                                                          const std::vector<std::vector<size_t>>&, T, const Limits&,
                                                          const std::vector<QuerySpec>&, bool);

}  // namespace pg::projection
