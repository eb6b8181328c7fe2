// The values pass: constants against what they stand for. A value compared
// with or given to an enum fluent belongs to its domain, one given to a
// numeric fluent is a number; a constant probability is in [0,1]; the
// horizon of solve is not negative; waitTime waits a number of seconds;
// initial values and distributions fit their fluent. Every subterm of a
// clause's programs, conditions and effects is visited (the shapes are the
// names pass's business).
#include <algorithm>

#include "ast/printer.hpp"
#include "check/passes.hpp"
#include "check/syntax_util.hpp"
#include "domain/clause_kinds.hpp"

namespace pg::check {

using domain::FluentDecl;
using domain::FluentType;
using syntax::SynKind;
using syntax::SynTerm;

namespace {

struct ValuesPass {
  const domain::Domain& d;
  support::Diagnostics& diags;

  void err(const SynTerm& t, const std::string& msg) { diags.error(t.loc, msg); }

  // A constant that stands for itself: an atom that is no fluent and no
  // parameter (variables and compound terms are not constants).
  bool constant_atom(const SynTerm& v) const {
    return v.kind == SynKind::Atom && !fluent_of(d, v) && !d.params.count(v.name);
  }

  // `v` compared with or given to fluent `fl`.
  void check_enum(const SynTerm& fl, const SynTerm& v) {
    const FluentDecl* f = fluent_of(d, fl);
    if (f && f->type == FluentType::Bool) {
      // (a boolean fluent's values are true and false: a number or another constant is a mistake)
      // (a number: a literal or constant arithmetic; an atom is a constant
      // or a parameter, whose value the loader has checked)
      const bool number = v.kind != SynKind::Atom && const_number(v).has_value();
      if (number || (constant_atom(v) && v.name != "true" && v.name != "false"))
        err(v, "value " + q(text(v)) + " is not true or false, but fluent " + q(text(fl)) + " is boolean");
      return;
    }
    if (!f || f->type != FluentType::Enum) {
      if (f && f->type == FluentType::Number && v.kind == SynKind::Atom && v.name != "nil" && !fluent_of(d, v))
        err(v, "value " + q(v.name) + " is not a number, but fluent " + q(text(fl)) + " is numeric");
      return;
    }
    if (v.kind != SynKind::Atom || fluent_of(d, v)) return;
    if (is_nil(v)) return;
    for (ast::T x : f->values)
      if (x->is_atom() && ast::sym_name(x->name) == v.name) return;
    std::string dom;
    for (size_t i = 0; i < f->values.size(); ++i) dom += (i ? ", " : "") + ast::show(f->values[i]);
    err(v, "value " + q(v.name) + " is outside the domain of fluent " + q(text(fl)) + " [" + dom + "]");
  }

  // waitTime(X) of the prelude with a constant X that is not a number.
  void wait_time(const SynTerm& t) {
    const auto* p = d.proc(ast::sym("waitTime"), 1);
    if (!p || !p->from_stdlib) return;
    const SynTerm& x = t.args[0];
    const FluentDecl* f = fluent_of(d, x);
    // A fluent whose every value is a constant that is not a number.
    bool enum_no_number = f && f->type == FluentType::Enum &&
                          std::none_of(f->values.begin(), f->values.end(), [](ast::T v) { return v->is_num(); });
    bool bad = x.kind == SynKind::String || x.kind == SynKind::List ||
               (x.kind == SynKind::Atom && !f) || (f && f->type == FluentType::Bool) || enum_no_number;
    if (!bad) return;
    std::string why;
    if (f && f->type == FluentType::Bool) why = " (it is a boolean fluent)";
    if (enum_no_number) {
      why = " (its values are ";
      for (size_t i = 0; i < f->values.size(); ++i) why += (i ? ", " : "") + ast::show(f->values[i]);
      why += ")";
    }
    err(t, "waitTime(D) waits D seconds, but " + q(text(x)) + " is not a number" + why);
  }

  // A fluent term's constant arguments against the domains its declaration
  // gives them (fluent(at(room)): at(kitchen) needs kitchen in room).
  void fluent_args(const SynTerm& t) {
    const FluentDecl* f = fluent_of(d, t);
    if (!f || t.kind != SynKind::Compound) return;
    for (size_t i = 0; i < t.args.size() && i < f->param_domains.size(); ++i) {
      const SynTerm& a = t.args[i];
      if (a.kind != SynKind::Number && !constant_atom(a)) continue;
      auto elems = d.domain_elems(f->param_domains[i]);
      if (!elems) continue;  // (a variable: any value)
      bool in = false;
      for (ast::T x : *elems) {
        if (a.kind == SynKind::Atom ? x->is_atom() && ast::sym_name(x->name) == a.name
                                    : x->is_num() && const_number(a) && x->num == *const_number(a))
          in = true;
      }
      if (in) continue;
      std::string dom;
      for (size_t k = 0; k < elems->size() && k < 8; ++k) dom += (k ? ", " : "") + ast::show((*elems)[k]);
      if (elems->size() > 8) dom += ", ...";
      err(a, "argument " + q(text(a)) + " of fluent " + q(ast::sym_name(f->name) + "/" + std::to_string(f->arity)) +
                 " is outside its domain " + q(ast::show(f->param_domains[i])) + " [" + dom + "]");
    }
  }

  // An operand of arithmetic or of an order comparison, or a probability:
  // a fluent with no numeric value is a mistake (a boolean one, or an
  // enumeration of constants).
  void numeric_operand(const SynTerm& op, const SynTerm& a) {
    const FluentDecl* f = fluent_of(d, a);
    if (!f) return;
    const bool no_number =
        f->type == FluentType::Bool ||
        (f->type == FluentType::Enum && std::none_of(f->values.begin(), f->values.end(), [](ast::T v) { return v->is_num(); }));
    if (!no_number) return;
    err(a, "fluent " + q(text(a)) + " is " + (f->type == FluentType::Bool ? "boolean" : "an enumeration of constants") +
               ", not a number, in " + q(text(op)));
  }

  void visit(const SynTerm& t) {
    if (t.kind == SynKind::Compound) {
      const std::string& n = t.name;
      size_t ar = t.args.size();
      fluent_args(t);
      if (ar == 2 && (n == "+" || n == "-" || n == "*" || n == "/" || n == "<" || n == ">" || n == "=<" || n == ">=" ||
                      n == "<=")) {  // (the operators the names pass reads as arithmetic and comparisons)
        numeric_operand(t, t.args[0]);
        numeric_operand(t, t.args[1]);
      } else if (ar == 1 && n == "-") {
        numeric_operand(t, t.args[0]);
      } else if (n == "prob" && (ar == 2 || ar == 3)) {
        numeric_operand(t, t.args[0]);
      }
      if ((n == "=" || n == "\\=" || n == "!=") && ar == 2) {
        check_enum(t.args[0], t.args[1]);
        check_enum(t.args[1], t.args[0]);
      } else if ((n == "assign" || n == ":=") && ar == 2) {
        if (!(n == ":=" && fluent_of(d, t.args[0]) && t.args[0].name == "start")) check_enum(t.args[0], t.args[1]);
      } else if (n == "prob" && (ar == 2 || ar == 3)) {
        auto c = const_number(t.args[0]);
        if (c && (c->sign() < 0 || *c > support::Num(1)))
          err(t.args[0], "probability " + text(t.args[0]) + " is outside [0,1]");
      } else if (n == "solve" && ar == 3) {
        auto h = const_number(t.args[1]);
        if (h && h->sign() < 0) err(t.args[1], "the horizon " + text(t.args[1]) + " of 'solve' must be >= 0");
      } else if (n == "waitTime" && ar == 1) {
        wait_time(t);
      }
    }
    for (auto& a : t.args) visit(a);
  }

  void initially(const SynTerm& c) {
    const SynTerm& f = c.args[0];
    fluent_args(f);
    const FluentDecl* fd = fluent_of(d, f);
    if (!fd) return;  // the names pass reports it
    const SynTerm& v = c.args[1];
    if (v.kind == SynKind::List && !v.args.empty() && is_op(v.args[0], ":", 2)) {
      bool any_pos = false;
      for (auto& e : v.args) {
        if (!is_op(e, ":", 2)) continue;  // the names pass reports it
        auto w = const_number(e.args[0]);
        if (!w) {
          err(e.args[0], "the weight " + q(text(e.args[0])) + " must be a number");
          continue;
        }
        if (w->sign() < 0) err(e.args[0], "negative initial weight " + text(e.args[0]));
        if (w->sign() > 0) any_pos = true;
        init_value(f, *fd, e.args[1]);
      }
      if (!any_pos) err(v, "initial weights of " + q(text(f)) + " are all zero");
    } else {
      init_value(f, *fd, v);
    }
  }

  void init_value(const SynTerm& f, const FluentDecl& fd, const SynTerm& v) {
    if (fd.type == FluentType::Bool && !(v.kind == SynKind::Atom && (v.name == "true" || v.name == "false")))
      err(v, "initial value " + q(text(v)) + " of boolean fluent " + q(text(f)) + " must be true or false");
    else if (fd.type == FluentType::Number && !const_number(v))
      err(v, "initial value " + q(text(v)) + " of numeric fluent " + q(text(f)) + " must be a number");
    else
      check_enum(f, v);
  }

  void clause(const SynTerm& c) {
    if (c.kind != SynKind::Compound) return;
    auto kind = domain::clause_kind(c.name, c.args.size());
    if (!kind) return;
    switch (*kind) {
      case domain::ClauseKind::Proc:
      case domain::ClauseKind::Poss:
      case domain::ClauseKind::Process:
      case domain::ClauseKind::Query:
        if (kind == domain::ClauseKind::Query && c.args.size() == 2 && constant_atom(c.args[1]) &&
            c.args[1].name != "true" && c.args[1].name != "false")
          err(c.args[1], "the query " + q(text(c.args[0])) + " is the constant " + q(c.args[1].name) +
                             ": neither a formula nor a number (no fluent or parameter has that name)");
        return visit(c.args[1]);
      case domain::ClauseKind::Action:
        if (c.args.size() == 2) visit(c.args[1]);
        return;
      case domain::ClauseKind::InitialBelief:
        return visit(c.args[0]);
      case domain::ClauseKind::Initially:
        return initially(c);
      case domain::ClauseKind::Domain:
      case domain::ClauseKind::Fluent:
      case domain::ClauseKind::Observable:
      case domain::ClauseKind::Param:
      case domain::ClauseKind::Include:
        return;
    }
  }
};

}  // namespace

void values_clause(const domain::Domain& d, const SynTerm& clause, support::Diagnostics& diags) {
  ValuesPass{d, diags}.clause(clause);
}

void values_term(const domain::Domain& d, const SynTerm& t, support::Diagnostics& diags) { ValuesPass{d, diags}.visit(t); }

}  // namespace pg::check
