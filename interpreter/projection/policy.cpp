#include "projection/policy.hpp"

#include <deque>
#include <map>

#include "ast/printer.hpp"
#include "projection/closed_loop.hpp"

namespace pg::projection {

using semantics::RuntimeError;
using support::Rational;

namespace {

Policy failed_policy(RuntimeError err) {
  Policy p;
  p.error = std::move(err);
  return p;
}

// The policy of a closed-loop outcome without an error.
template <class W>
Policy policy_from(ClosedStepper<W>& st, belief::Updater<W>& u, Outcome<W>& o,
                   const std::vector<std::pair<std::string, T>>& watch, bool exact) {
  Policy pol;
  st.add_solve_stats(o.stats);
  pol.stats = o.stats;
  W total = o.final + o.blocked + o.cut;
  if (support::is_zero(total)) total = W(1);
  auto text = [&](const W& w) { return exact ? support::exact_text(w) : std::string(); };
  // The probability of reaching each decision, and the first decisions (those
  // reached from the solves begun), from the projection's notes.
  std::map<uint32_t, W> reach;
  std::vector<std::pair<uint32_t, W>> first;
  W value{};
  bool has_value = false;
  for (auto& [note, w] : o.notes) {
    if (!(note & kEntryNote)) {
      reach[note] += w;
      continue;
    }
    const auto& v = st.solver().value_node(note & ~kEntryNote);
    value += w * v.value;
    has_value = true;
    for (auto& [d, p] : v.next) {
      auto id = d;  // clang 14 cannot capture a structured binding
      auto it = std::find_if(first.begin(), first.end(), [&](auto& x) { return x.first == id; });
      if (it == first.end())
        first.push_back({id, w * p});
      else
        it->second += w * p;
    }
  }
  if (has_value) {
    pol.value = support::to_double(value / total);
    pol.value_exact = text(value / total);
  }
  // Breadth-first from the first decisions, following the options taken.
  std::map<uint32_t, size_t> index;
  std::deque<uint32_t> queue;
  auto node_of = [&](uint32_t d) {
    auto [it, fresh] = index.emplace(d, pol.nodes.size());
    if (fresh) {
      pol.nodes.emplace_back();
      queue.push_back(d);
    }
    return it->second;
  };
  for (auto& [d, w] : first) pol.roots.push_back(PolicyEdge{node_of(d), support::to_double(w / total), text(w / total)});
  while (!queue.empty()) {
    uint32_t id = queue.front();
    queue.pop_front();
    const auto& d = st.solver().decision(id);
    size_t at = index.at(id);
    PolicyNode n;
    W p = reach.count(id) ? reach[id] / total : W{};
    n.p = support::to_double(p);
    n.p_exact = text(p);
    n.time = d.time;
    for (auto& [wtext, f] : watch) {
      W b = u.bel(d.b, f);
      n.bel.push_back({wtext, support::to_double(b)});
      n.bel_exact.push_back(text(b));
    }
    n.choice_point = ast::show(d.choice);
    n.loc = ast::loc_of(d.choice);
    for (size_t i = 0; i < d.labels.size(); ++i) {
      const W& v = st.solver().value_node(d.values[i]).value;
      n.options.push_back(PolicyOption{ast::show(d.labels[i]), support::to_double(v), text(v)});
    }
    n.best = d.best;
    for (auto& [next, q] : st.solver().value_node(d.values[d.best]).next) {
      size_t k = node_of(next);
      n.next.push_back(PolicyEdge{k, support::to_double(q), text(q)});
    }
    pol.nodes[at] = std::move(n);
  }
  return pol;
}

}  // namespace

template <class W>
Policy build_policy(semantics::Engine& e, belief::Updater<W>& u, const std::vector<Start>& starts, const Limits& lim,
                    const std::vector<std::pair<std::string, T>>& watch, bool exact) {
  ClosedStepper<W> st(e, u, solve_options(lim));
  Outcome<W> o = project_exact<W>(st, starts, lim);
  if (o.error) return failed_policy(RuntimeError{o.error_loc, o.error_message});
  try {
    return policy_from(st, u, o, watch, exact);
  } catch (RuntimeError& err) {  // the engine's, evaluating a --watch belief: a value from here up
    return failed_policy(std::move(err));
  }
}

template Policy build_policy<double>(semantics::Engine&, belief::Updater<double>&, const std::vector<Start>&,
                                     const Limits&, const std::vector<std::pair<std::string, T>>&, bool);
template Policy build_policy<Rational>(semantics::Engine&, belief::Updater<Rational>&, const std::vector<Start>&,
                                       const Limits&, const std::vector<std::pair<std::string, T>>&, bool);

}  // namespace pg::projection
