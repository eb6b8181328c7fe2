#include "projection/query_form.hpp"

#include "ast/printer.hpp"
#include "check/checker.hpp"

namespace pg::projection {

QueryForm query_form(const domain::Domain& d, ast::T q) {
  static const ast::Sym dist = ast::sym("dist"), given = ast::sym("given");
  QueryForm f;
  while (q->is(given, 2)) {
    f.cond = f.cond ? ast::compound("&", {q->arg(1), f.cond}) : q->arg(1);
    q = q->arg(0);
  }
  if (q->is(dist, 1)) {
    f.kind = QueryKind::Distribution;
    f.expr = q->arg(0);
    return f;
  }
  f.expr = q;
  f.kind = check::is_formula(d, q) ? QueryKind::Probability : QueryKind::Expectation;
  return f;
}

bool dist_less(const DistValue& a, const DistValue& b) {
  if (a.is_num != b.is_num) return a.is_num;
  if (a.is_num) return a.num < b.num;
  return a.text < b.text;
}

bool dist_same(const DistValue& a, const DistValue& b) {
  if (a.is_num != b.is_num) return false;
  return a.is_num ? a.num == b.num : a.text == b.text;
}

DistValue dist_value(semantics::Engine& e, const QueryForm& f, semantics::State s) {
  DistValue v;
  if (check::is_formula(e.domain(), f.expr)) {
    v.text = e.holds(f.expr, s) ? "true" : "false";
    return v;
  }
  ast::T t = e.value(f.expr, s);
  v.is_num = t->is_num();
  if (v.is_num) v.num = t->num;
  v.text = ast::show(t);
  return v;
}

}  // namespace pg::projection
