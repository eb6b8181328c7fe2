#include "projection/report.hpp"

#include <cmath>
#include <type_traits>

#include "ast/printer.hpp"
#include "check/checker.hpp"

namespace pg::projection {

using support::Rational;

template <class W>
Sums<W> query_sums(semantics::Engine& e, const Outcome<W>& o, const std::vector<QuerySpec>& qs,
                   const std::function<const semantics::BeliefView*(const void*)>& bel) {
  Sums<W> r;
  r.final = o.final;
  r.blocked = o.blocked;
  r.cut = o.cut;
  r.stats = o.stats;
  const semantics::BeliefView* saved = e.belief();
  for (auto& q : qs) {
    bool prob = check::is_formula(e.domain(), q.expr);
    W acc{};
    for (auto& f : o.finals) {
      e.set_belief(bel ? bel(f.aux) : nullptr);
      if (prob) {
        if (e.holds(q.expr, f.s)) acc += f.w;
      } else {
        Num v = e.number_value(q.expr, f.s);
        if constexpr (std::is_same_v<W, Rational>) {
          // An overflow made the value a double; only finite ones have a fraction.
          if (!v.exact() && !std::isfinite(v.to_double()))
            throw semantics::RuntimeError{support::Loc{}, "the query '" + q.name + "' has the value " +
                                                                  v.to_string() + " in a final state (an overflow), " +
                                                                  "which --exact cannot add up; drop --exact"};
        }
        acc += f.w * support::weight_from<W>(v);
      }
    }
    e.set_belief(saved);
    r.acc.push_back(acc);
  }
  return r;
}

template <class W>
Report report_from_sums(const domain::Domain& d, const std::vector<Sums<W>>& parts, const std::vector<QuerySpec>& qs,
                        bool exact) {
  Report r;
  W final{}, blocked{}, cut{};
  std::vector<W> acc(qs.size());
  W policy{};
  bool has_policy = false;
  for (auto& p : parts) {
    policy += p.policy;
    has_policy = has_policy || p.has_policy;
    r.stats.decision_nodes += p.stats.decision_nodes;
    r.stats.memo_hits += p.stats.memo_hits;
    final += p.final;
    blocked += p.blocked;
    cut += p.cut;
    for (size_t i = 0; i < qs.size(); ++i) acc[i] += p.acc[i];
    r.stats.configurations += p.stats.configurations;
    r.stats.transitions += p.stats.transitions;
    r.stats.merges += p.stats.merges;
    if (p.stats.peak_configurations > r.stats.peak_configurations) {
      r.stats.peak_configurations = p.stats.peak_configurations;
      r.stats.peak_config_bytes = p.stats.peak_config_bytes;
    }
    r.stats.seconds = std::max(r.stats.seconds, p.stats.seconds);
    r.stats.peak_rss_kb = std::max(r.stats.peak_rss_kb, p.stats.peak_rss_kb);
    r.stats.terms = std::max(r.stats.terms, p.stats.terms);
    r.stats.states = std::max(r.stats.states, p.stats.states);
    r.stats.collected += p.stats.collected;
    r.stats.collections += p.stats.collections;
  }
  W total = final + blocked + cut;
  if (support::is_zero(total)) total = W(1);
  W fin = final / total, blk = blocked / total, ct = cut / total;
  r.final = support::to_double(fin);
  r.blocked = support::to_double(blk);
  r.cut = support::to_double(ct);
  if (has_policy) {
    W pv = policy / total;
    r.policy_value = support::to_double(pv);
    if (exact) r.policy_value_exact = support::exact_text(pv);
  }
  if (exact) {
    r.final_exact = support::exact_text(fin);
    r.blocked_exact = support::exact_text(blk);
    r.cut_exact = support::exact_text(ct);
  }
  for (size_t i = 0; i < qs.size(); ++i) {
    QueryResult qr;
    qr.name = qs[i].name;
    qr.formula = ast::show(qs[i].expr);
    qr.probability = check::is_formula(d, qs[i].expr);
    if (qr.probability) {
      W v = acc[i] / total;
      qr.value = support::to_double(v);
      if (exact) qr.exact = support::exact_text(v);
    } else if (!support::is_zero(final)) {
      W v = acc[i] / final;
      qr.value = support::to_double(v);
      if (exact) qr.exact = support::exact_text(v);
    }
    r.queries.push_back(std::move(qr));
  }
  return r;
}

template <class W>
Report make_report(semantics::Engine& e, const Outcome<W>& o, const std::vector<QuerySpec>& qs, bool exact,
                   const std::function<const semantics::BeliefView*(const void*)>& bel) {
  std::vector<Sums<W>> parts{query_sums(e, o, qs, bel)};
  return report_from_sums(e.domain(), parts, qs, exact);
}

template Sums<double> query_sums<double>(semantics::Engine&, const Outcome<double>&, const std::vector<QuerySpec>&,
                                         const std::function<const semantics::BeliefView*(const void*)>&);
template Sums<Rational> query_sums<Rational>(semantics::Engine&, const Outcome<Rational>&, const std::vector<QuerySpec>&,
                                             const std::function<const semantics::BeliefView*(const void*)>&);
template Report report_from_sums<double>(const domain::Domain&, const std::vector<Sums<double>>&,
                                         const std::vector<QuerySpec>&, bool);
template Report report_from_sums<Rational>(const domain::Domain&, const std::vector<Sums<Rational>>&,
                                           const std::vector<QuerySpec>&, bool);
template Report make_report<double>(semantics::Engine&, const Outcome<double>&, const std::vector<QuerySpec>&, bool,
                                    const std::function<const semantics::BeliefView*(const void*)>&);
template Report make_report<Rational>(semantics::Engine&, const Outcome<Rational>&, const std::vector<QuerySpec>&,
                                      bool, const std::function<const semantics::BeliefView*(const void*)>&);

}  // namespace pg::projection
