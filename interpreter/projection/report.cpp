#include "projection/report.hpp"

#include <cmath>
#include <map>
#include <type_traits>

#include "ast/printer.hpp"
#include "check/checker.hpp"

namespace pg::projection {

using support::Rational;

namespace {

struct DistLess {
  bool operator()(const DistValue& a, const DistValue& b) const { return dist_less(a, b); }
};

}  // namespace

namespace {

template <class W>
Sums<W> sums_of(semantics::Engine& e, const Outcome<W>& o, const std::vector<QuerySpec>& qs,
                const std::function<const semantics::BeliefView*(const void*)>& bel) {
  Sums<W> r;
  r.final = o.final;
  r.blocked = o.blocked;
  r.cut = o.cut;
  r.stats = o.stats;
  const semantics::BeliefView* saved = e.belief();
  for (auto& q : qs) try {
    QueryForm form = query_form(e.domain(), q.expr);
    QuerySum<W> qsum;
    std::map<DistValue, W, DistLess> dist;
    for (auto& f : o.finals) {
      e.set_belief(bel ? bel(f.aux) : nullptr);
      if (form.cond && !e.holds(form.cond, f.s)) continue;
      qsum.cond += f.w;
      switch (form.kind) {
        case QueryKind::Probability:
          if (e.holds(form.expr, f.s)) qsum.acc += f.w;
          break;
        case QueryKind::Distribution:
          dist[dist_value(e, form, f.s)] += f.w;
          break;
        case QueryKind::Expectation: {
          Num v = e.number_value(form.expr, f.s);
          if constexpr (std::is_same_v<W, Rational>) {
            // An overflow made the value a double; only finite ones have a fraction.
            if (!v.exact() && !std::isfinite(v.to_double())) {
              e.set_belief(saved);
              r.error = semantics::RuntimeError{support::Loc{}, "the query '" + q.name + "' has the value " +
                                                                    v.to_string() + " in a final state (an overflow), " +
                                                                    "which --exact cannot add up; drop --exact"};
              return r;
            }
          }
          qsum.acc += f.w * support::weight_from<W>(v);
          break;
        }
      }
    }
    e.set_belief(saved);
    qsum.dist.assign(dist.begin(), dist.end());
    r.acc.push_back(std::move(qsum));
  } catch (semantics::RuntimeError& err) {
    locate_query_error(err, q);
    throw;
  }
  r.explained = o.explained;
  for (auto& en : o.stuck_ends) {
    e.set_belief(bel && en.at.aux ? bel(en.at.aux) : nullptr);
    explain_blocked(e, en.at, en.w, r.explain);
  }
  for (auto& en : o.cut_ends) {
    e.set_belief(bel && en.at.aux ? bel(en.at.aux) : nullptr);
    explain_cut(e, en.at, en.horizon, en.time, en.w, r.explain);
  }
  e.set_belief(saved);
  return r;
}

}  // namespace

template <class W>
Sums<W> query_sums(semantics::Engine& e, const Outcome<W>& o, const std::vector<QuerySpec>& qs,
                   const std::function<const semantics::BeliefView*(const void*)>& bel) {
  Sums<W> r;
  if ((r.error = error_of(o))) return r;
  const semantics::BeliefView* saved = e.belief();
  try {
    return sums_of(e, o, qs, bel);
  } catch (semantics::RuntimeError& err) {  // the engine's error evaluating a query: a value from here up
    e.set_belief(saved);
    r.error = std::move(err);
    return r;
  }
}

template <class W>
Report report_from_sums(const domain::Domain& d, const std::vector<Sums<W>>& parts, const std::vector<QuerySpec>& qs,
                        bool exact) {
  for (auto& p : parts)
    if (p.error) return failed_report(*p.error);
  Report r;
  W final{}, blocked{}, cut{};
  std::vector<W> acc(qs.size()), cond(qs.size());
  std::vector<std::map<DistValue, W, DistLess>> dist(qs.size());
  bool explained = false;
  ExplainSums<W> explain;
  W policy{};
  bool has_policy = false;
  for (auto& p : parts) {
    explained = explained || p.explained;
    explain.add(p.explain);
    policy += p.policy;
    has_policy = has_policy || p.has_policy;
    r.stats.decision_nodes += p.stats.decision_nodes;
    r.stats.memo_hits += p.stats.memo_hits;
    final += p.final;
    blocked += p.blocked;
    cut += p.cut;
    for (size_t i = 0; i < qs.size(); ++i) {
      acc[i] += p.acc[i].acc;
      cond[i] += p.acc[i].cond;
      for (auto& [v, w] : p.acc[i].dist) dist[i][v] += w;
    }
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
  if (explained) r.explain = explanation_of(explain, total, exact);
  for (size_t i = 0; i < qs.size(); ++i) {
    QueryForm form = query_form(d, qs[i].expr);
    QueryResult qr;
    qr.name = qs[i].name;
    qr.formula = ast::show(qs[i].expr);
    qr.probability = form.kind == QueryKind::Probability;
    qr.distribution = form.kind == QueryKind::Distribution;
    // Unconditioned probabilities and distributions are masses over all
    // runs; expectations and everything under given(_, G) are relative to
    // the final runs where G holds.
    W den = form.cond ? cond[i] : form.kind == QueryKind::Expectation ? final : total;
    if (support::is_zero(den)) {
      qr.undefined = form.cond != nullptr;
      if (form.kind == QueryKind::Probability && !form.cond) qr.value = 0;  // total is never 0
      r.queries.push_back(std::move(qr));
      continue;
    }
    if (form.kind == QueryKind::Distribution) {
      for (auto& [v, w] : dist[i]) {
        DistEntry de;
        de.value = v;
        W p = w / den;
        de.p = support::to_double(p);
        if (exact) de.exact = support::exact_text(p);
        qr.values.push_back(std::move(de));
      }
    } else {
      W v = acc[i] / den;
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
