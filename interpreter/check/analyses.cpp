// Analyses other modules ask of a loaded domain: whether a plan appeals to
// beliefs (it is then projected in closed loop and GOLOG_rp-checked), and
// whether a term is a formula (a probability query) or a number.
#include <unordered_set>

#include "check/checker.hpp"

namespace pg::check {

namespace {

// Whether `t` or a procedure it calls uses bel, btest or solve (which
// decides from beliefs); each term and procedure body is visited once.
bool belief_use(const domain::Domain& d, ast::T t, std::unordered_set<ast::T>& seen) {
  if (!seen.insert(t).second) return false;
  if (t->op == ast::Op::Bel || t->op == ast::Op::BTest || t->op == ast::Op::Solve) return true;
  if ((t->is_atom() || t->is_compound()) && t->op == ast::Op::User)
    if (const auto* p = d.proc(t->name, t->arity); p && belief_use(d, p->body, seen)) return true;
  for (ast::T a : t->args())
    if (belief_use(d, a, seen)) return true;
  return false;
}

}  // namespace

bool uses_belief(const domain::Domain& d, const std::string& main) {
  const auto* p = d.proc(ast::sym(main), 0);
  if (!p) return false;
  std::unordered_set<ast::T> seen;
  return belief_use(d, p->body, seen);
}

bool is_formula(const domain::Domain& d, ast::T t) {
  if (t->op == ast::Op::True || t->op == ast::Op::False || ast::is_formula_op(t->op)) return true;
  if (t->is_atom() || t->is_compound()) {
    const auto* f = d.fluent(t->name, t->arity);
    return f && f->type == domain::FluentType::Bool;
  }
  return false;
}

}  // namespace pg::check
