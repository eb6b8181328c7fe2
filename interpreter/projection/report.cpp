#include "projection/report.hpp"

#include "ast/printer.hpp"
#include "check/checker.hpp"

namespace pg::projection {

using support::Rational;

template <class W>
Report make_report(semantics::Engine& e, const Outcome<W>& o, const std::vector<QuerySpec>& qs, bool exact,
                   const std::function<const semantics::BeliefView*(const void*)>& bel) {
  Report r;
  W total = o.final + o.blocked + o.cut;
  if (support::is_zero(total)) total = W(1);
  W fin = o.final / total, blk = o.blocked / total, cut = o.cut / total;
  r.final = support::to_double(fin);
  r.blocked = support::to_double(blk);
  r.cut = support::to_double(cut);
  if (exact) {
    r.final_exact = support::exact_text(fin);
    r.blocked_exact = support::exact_text(blk);
    r.cut_exact = support::exact_text(cut);
  }
  r.stats = o.stats;
  const semantics::BeliefView* saved = e.belief();
  for (auto& q : qs) {
    QueryResult qr;
    qr.name = q.name;
    qr.formula = ast::show(q.expr);
    qr.probability = check::is_formula(e.domain(), q.expr);
    W acc{};
    for (auto& f : o.finals) {
      e.set_belief(bel ? bel(f.aux) : nullptr);
      if (qr.probability) {
        if (e.holds(q.expr, f.s)) acc += f.w;
      } else {
        Num v = e.number_value(q.expr, f.s);
        acc += f.w * support::weight_from<W>(v);
      }
    }
    e.set_belief(saved);
    if (qr.probability) {
      W v = acc / total;
      qr.value = support::to_double(v);
      if (exact) qr.exact = support::exact_text(v);
    } else if (!support::is_zero(o.final)) {
      W v = acc / o.final;
      qr.value = support::to_double(v);
      if (exact) qr.exact = support::exact_text(v);
    }
    r.queries.push_back(std::move(qr));
  }
  return r;
}

template Report make_report<double>(semantics::Engine&, const Outcome<double>&, const std::vector<QuerySpec>&, bool,
                                    const std::function<const semantics::BeliefView*(const void*)>&);
template Report make_report<Rational>(semantics::Engine&, const Outcome<Rational>&, const std::vector<QuerySpec>&,
                                      bool, const std::function<const semantics::BeliefView*(const void*)>&);

}  // namespace pg::projection
