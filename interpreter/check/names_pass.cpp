// The names pass: declarations and uses agree (names, arities, variables in
// scope, the shape of each construct). Unknown names get the closest known
// one ("did you mean ...?", support/suggest.hpp).
#include <algorithm>

#include "ast/printer.hpp"
#include "check/passes.hpp"
#include "check/syntax_util.hpp"
#include "domain/clause_kinds.hpp"
#include "support/suggest.hpp"

namespace pg::check {

using domain::FluentDecl;
using domain::FluentType;
using domain::sig_text;
using syntax::SynKind;
using syntax::SynTerm;

namespace {

struct NamesPass {
  const domain::Domain& d;
  support::Diagnostics& diags;

  void err(const SynTerm& t, const std::string& msg) { diags.error(t.loc, msg); }

  const FluentDecl* fluent(const SynTerm& t) { return fluent_of(d, t); }

  // Any fluent of this name with another arity (for arity messages).
  const FluentDecl* fluent_other_arity(const std::string& name, size_t arity) {
    for (auto& [k, f] : d.fluents())
      if (ast::sym_name(f.name) == name && f.arity != arity) return &f;
    return nullptr;
  }

  // "fluent 'f' takes 2 arguments, not 1" when f exists with another arity.
  bool fluent_arity(const SynTerm& t) {
    const FluentDecl* o = fluent_other_arity(t.name, t.args.size());
    if (!o) return false;
    err(t, "fluent " + q(t.name) + " takes " + arguments(o->arity) + ", not " + std::to_string(t.args.size()));
    return true;
  }

  // "undefined fluent 'g' (did you mean 'f'?)"; compounds as 'g/2'.
  void undefined_fluent(const SynTerm& t) {
    std::string shown = t.kind == SynKind::Compound ? sig_text(ast::sym(t.name), static_cast<uint32_t>(t.args.size()))
                                                    : text(t);
    err(t, "undefined fluent " + q(shown) + support::did_you_mean(t.name, fluent_names(d)));
  }

  bool is_builtin_action(const SynTerm& t) {
    return (t.kind == SynKind::Atom || t.kind == SynKind::Compound) &&
           d.is_builtin_action(ast::sym(t.name), static_cast<uint32_t>(t.args.size()));
  }

  void unbound(const SynTerm& v, const Scope& sc) {
    if (!in_scope(sc, v.name) && v.name != "_") err(v, "unbound variable " + q(v.name));
  }

  // ---- values
  void value(const SynTerm& t, const Scope& sc) {
    switch (t.kind) {
      case SynKind::Number:
      case SynKind::String:
      case SynKind::Atom:
        return;
      case SynKind::Var:
        return unbound(t, sc);
      case SynKind::List:
        for (auto& a : t.args) value(a, sc);
        return;
      case SynKind::Compound:
        break;
    }
    const std::string& n = t.name;
    size_t ar = t.args.size();
    if ((n == "+" || n == "-" || n == "*" || n == "/") && (ar == 2 || (n == "-" && ar == 1))) {
      for (auto& a : t.args) value(a, sc);
      return;
    }
    if (n == ":=" && ar == 2) return err(t, "':=' is only allowed in the effect list of an action declaration");
    if (is_formula_syn(t)) return formula(t, sc);
    if (n == "bel" && ar == 1) return formula(t.args[0], sc);
    if (!fluent(t) && fluent_arity(t)) return;
    for (auto& a : t.args) value(a, sc);  // a fluent's arguments, or a constructor term's
  }

  // A query: given(Q, G) (G a formula), dist(E), a formula or a value.
  void query(const SynTerm& e) {
    if (is_op(e, "given", 2)) {
      query(e.args[0]);
      formula(e.args[1], {});
    } else if (is_op(e, "dist", 1)) {
      query(e.args[0]);
    } else if (is_formula_term(d, e)) {
      formula(e, {});
    } else {
      value(e, {});
    }
  }

  // ---- formulas
  void formula(const SynTerm& t, const Scope& sc) {
    switch (t.kind) {
      case SynKind::Var:
        if (!in_scope(sc, t.name)) err(t, "unbound variable " + q(t.name));
        return;
      case SynKind::Number:
      case SynKind::String:
      case SynKind::List:
        return err(t, q(text(t)) + " is not a formula");
      case SynKind::Atom: {
        if (t.name == "true" || t.name == "false") return;
        const FluentDecl* f = fluent(t);
        if (!f) {
          if (!fluent_arity(t)) undefined_fluent(t);
          return;
        }
        if (f->type != FluentType::Bool && f->type != FluentType::Any)
          err(t, "fluent " + q(t.name) + " is not boolean; compare it with a value (e.g. " + t.name + " = ...)");
        return;
      }
      case SynKind::Compound:
        break;
    }
    const std::string& n = t.name;
    size_t ar = t.args.size();
    if ((n == "&" || n == "v" || n == "=>" || n == "<=>") && ar == 2) {
      formula(t.args[0], sc);
      formula(t.args[1], sc);
      return;
    }
    if ((n == "and" || n == "or") && ar >= 2) {
      for (auto& a : t.args) formula(a, sc);
      return;
    }
    if ((n == "neg" || n == "not") && ar == 1) return formula(t.args[0], sc);
    if ((n == "=" || n == "\\=" || n == "!=" || n == "<" || n == "=<" || n == "<=" || n == ">" || n == ">=") && ar == 2) {
      value(t.args[0], sc);
      value(t.args[1], sc);
      return;
    }
    if (n == ":=" && ar == 2) return err(t, "':=' is only allowed in the effect list of an action declaration");
    if ((n == "some" || n == "all") && ar == 2) {
      const SynTerm& b = t.args[0];
      Scope inner = sc;
      if (b.kind == SynKind::Var && n == "some") {
        inner.push_back(b.name);
        if (!binds_btest(t.args[1], b.name))
          err(b, "variable " + q(b.name) + " has no domain: write some(" + b.name +
                     " : Domain, F), or bind it with a conjunct btest(F, " + b.name + ")");
        formula(t.args[1], inner);
        return;
      }
      if (!is_op(b, ":", 2) || b.args[0].kind != SynKind::Var) return err(b, "expected '" + n + "(X : Domain, Formula)'");
      domain_ref(b.args[1], sc);
      inner.push_back(b.args[0].name);
      formula(t.args[1], inner);
      return;
    }
    if (n == "btest" && ar == 2) {
      formula(t.args[0], sc);
      if (t.args[1].kind != SynKind::Var)
        value(t.args[1], sc);
      else if (!in_scope(sc, t.args[1].name))
        err(t.args[1], "unbound variable " + q(t.args[1].name));
      return;
    }
    if (n == "bel" && ar == 1) return err(t, "bel(F) is a number; compare it, e.g. bel(F) >= 0.9");
    if (const FluentDecl* f = fluent(t)) {
      if (f->type != FluentType::Bool && f->type != FluentType::Any)
        err(t, "fluent " + q(text(t)) + " is not boolean; compare it with a value");
      value(t, sc);
      return;
    }
    if (!fluent_arity(t)) undefined_fluent(t);
  }

  bool binds_btest(const SynTerm& f, const std::string& v) {
    if (is_op(f, "btest", 2) && f.args[1].kind == SynKind::Var && f.args[1].name == v) return true;
    if ((is_op(f, "&", 2)) || (f.kind == SynKind::Compound && f.name == "and"))
      for (auto& a : f.args)
        if (binds_btest(a, v)) return true;
    return false;
  }

  void domain_ref(const SynTerm& dref, const Scope& sc) {
    switch (dref.kind) {
      case SynKind::List:
        for (auto& a : dref.args) value(a, sc);
        return;
      case SynKind::Atom:
        if (dref.name == "bool" || is_nil(dref)) return;
        if (!d.domains.count(ast::sym(dref.name)))
          err(dref, "undefined domain " + q(dref.name) + support::did_you_mean(dref.name, domain_names(d)));
        return;
      case SynKind::Var:
        if (!in_scope(sc, dref.name)) err(dref, "unbound variable " + q(dref.name));
        return;
      case SynKind::Number:
      case SynKind::String:
      case SynKind::Compound:
        return err(dref, "expected a domain name or a list, got " + q(text(dref)));
    }
  }

  // let(X = E, P), foreach(X : D, P), pickBest(X : D, P): the binder, then P
  // with X in scope.
  void binder_program(const SynTerm& t, const Scope& sc) {
    const SynTerm& b = t.args[0];
    bool let = t.name == "let";
    if (!is_op(b, let ? "=" : ":", 2) || b.args[0].kind != SynKind::Var)
      return err(b, let ? "expected 'let(X = Expression, Program)'" : "expected '" + t.name + "(X : Domain, Program)'");
    if (let)
      value(b.args[1], sc);
    else
      domain_ref(b.args[1], sc);
    Scope inner = sc;
    inner.push_back(b.args[0].name);
    program(t.args[1], inner);
  }

  // ---- programs
  void program(const SynTerm& t, const Scope& sc) {
    switch (t.kind) {
      case SynKind::Var:
        if (!in_scope(sc, t.name)) err(t, "unbound variable " + q(t.name));
        return;
      case SynKind::Number:
      case SynKind::String:
        return err(t, q(text(t)) + " is not a program");
      case SynKind::List:
        for (auto& a : t.args) program(a, sc);
        return;
      case SynKind::Atom:
      case SynKind::Compound:
        break;
    }
    const std::string& n = t.name;
    size_t ar = t.args.size();
    if (is_nil(t)) return;
    if (n == "?" && ar == 1) return formula(t.args[0], sc);
    if (n == "if" && (ar == 2 || ar == 3)) {
      formula(t.args[0], sc);
      for (size_t i = 1; i < ar; ++i) program(t.args[i], sc);
      return;
    }
    if (n == "while" && ar == 2) {
      formula(t.args[0], sc);
      program(t.args[1], sc);
      return;
    }
    if (n == "prob" && (ar == 2 || ar == 3)) {  // a constant probability: values_pass.cpp
      value(t.args[0], sc);
      for (size_t i = 1; i < ar; ++i) program(t.args[i], sc);
      return;
    }
    if ((n == "withPol" || n == "conc") && ar == 2) {
      program(t.args[0], sc);
      program(t.args[1], sc);
      return;
    }
    if ((n == "let" || n == "foreach" || n == "pickBest") && ar == 2) return binder_program(t, sc);
    if (n == "print" && ar == 1) return any_term(t.args[0], sc);
    if (n == "solve" && ar == 3) {  // LANGUAGE.md §8; where it may appear: solve_check.cpp
      program(t.args[0], sc);
      value(t.args[1], sc);
      if (is_formula_term(d, t.args[2]))
        err(t.args[2], "the utility " + q(text(t.args[2])) + " of 'solve' must be a numeric expression, not a formula");
      else
        value(t.args[2], sc);
      return;
    }
    if (n == "ndet" && (ar == 1 || ar == 2)) {
      if (ar == 1 && is_nil(t.args[0])) return err(t, "'ndet' needs at least one option");
      if (ar == 1 && t.args[0].kind != SynKind::List) return err(t.args[0], "expected ndet([P1, ..., Pn]) or ndet(P1, P2)");
      if (ar == 1 && t.args[0].args.empty()) return err(t, "'ndet' needs at least one option");
      for (auto& a : ar == 1 ? t.args[0].args : t.args) program(a, sc);
      return;
    }
    if (n == ":=" && ar == 2)
      return err(t, "':=' is only allowed in the effect list of an action declaration; in a program use assign(F, V)");
    if (is_builtin_action(t)) return builtin_action(t, sc);
    ast::Sym s = ast::sym(n);
    uint32_t a = static_cast<uint32_t>(ar);
    if (d.action(s, a)) {
      for (auto& x : t.args) value(x, sc);
      return;
    }
    if (d.proc(s, a)) {
      for (auto& x : t.args) any_term(x, sc);
      return;
    }
    // Arity mistakes, then undefined names.
    for (auto& [k, pd] : d.procs)
      if (pd.name == s) return err(t, "procedure " + q(n) + " takes " + arguments(pd.arity) + ", not " + std::to_string(ar));
    for (auto& [k, ad] : d.actions)
      if (ad.name == s) return err(t, "action " + q(n) + " takes " + arguments(ad.arity) + ", not " + std::to_string(ar));
    for (const char* b : {"send", "reply", "tUpdate", "set", "clip", "assign"})
      if (n == b)
        return err(t, "built-in action " + q(n) + " takes " +
                          (n == "tUpdate" || n == "set" || n == "clip" ? "1 argument" : "2 arguments") + ", not " +
                          std::to_string(ar));
    if (fluent(t)) return err(t, q(text(t)) + " is a fluent, not a program; to wait for it write ?(" + text(t) + ")");
    err(t, "undefined procedure or action " + q(sig_text(s, a)) + support::did_you_mean(n, program_names(d)));
  }

  void any_term(const SynTerm& t, const Scope& sc) {
    if (t.kind == SynKind::Var) {
      if (!in_scope(sc, t.name)) err(t, "unbound variable " + q(t.name));
      return;
    }
    for (auto& a : t.args) any_term(a, sc);
  }

  // The fluent an effect, set, clip or assign changes.
  void fluent_ref(const SynTerm& f, const Scope& sc, bool relational) {
    const FluentDecl* fd = fluent(f);
    if (!fd) {
      if (f.kind == SynKind::Var) {
        if (!in_scope(sc, f.name)) err(f, "unbound variable " + q(f.name));
        return;
      }
      if (!fluent_arity(f)) undefined_fluent(f);
      return;
    }
    if (fd->builtin && f.name == "start") err(f, "'start' changes only through tUpdate(T)");
    if (relational && fd->type != FluentType::Bool)
      err(f, "set/clip need a boolean fluent, but " + q(text(f)) + " is not boolean");
    for (auto& a : f.args) value(a, sc);
  }

  void builtin_action(const SynTerm& t, const Scope& sc) {
    const std::string& n = t.name;
    if (n == "set" || n == "clip") return fluent_ref(t.args[0], sc, true);
    if (n == "assign") {
      fluent_ref(t.args[0], sc, false);
      value(t.args[1], sc);
      return;
    }
    for (auto& a : t.args) value(a, sc);
  }

  // ---- effects
  void effect(const SynTerm& e, const Scope& sc) {
    if (e.kind == SynKind::List) {
      for (auto& a : e.args) effect(a, sc);
      return;
    }
    if (is_nil(e)) return;
    if (is_op(e, ":=", 2)) {
      const SynTerm& f = e.args[0];
      fluent_ref(f, sc, false);
      if (fluent(f) && f.name == "start") return;
      value(e.args[1], sc);
      return;
    }
    if (e.kind == SynKind::Compound && e.name == "if" && (e.args.size() == 2 || e.args.size() == 3)) {
      formula(e.args[0], sc);
      for (size_t i = 1; i < e.args.size(); ++i) effect(e.args[i], sc);
      return;
    }
    if (is_op(e, "foreach", 2) && is_op(e.args[0], ":", 2) && e.args[0].args[0].kind == SynKind::Var) {
      domain_ref(e.args[0].args[1], sc);
      Scope inner = sc;
      inner.push_back(e.args[0].args[0].name);
      effect(e.args[1], inner);
      return;
    }
    err(e, "not an effect: " + q(text(e)) + " (expected Fluent := Value, if(Condition, Effects) or a list of effects)");
  }

  // ---- clauses
  static Scope head_scope(const SynTerm& h) {
    Scope sc;
    for (auto& a : h.args)
      if (a.kind == SynKind::Var) sc.push_back(a.name);
    return sc;
  }

  void clause(const SynTerm& c) {
    if (c.kind != SynKind::Compound) return;  // reported by the loader
    auto kind = domain::clause_kind(c.name, c.args.size());
    if (!kind) return;  // reported by the loader
    switch (*kind) {
      case domain::ClauseKind::Proc:
        return program(c.args[1], head_scope(c.args[0]));
      case domain::ClauseKind::Action:
        for (auto& a : c.args[0].args)
          if (a.kind != SynKind::Var && a.kind != SynKind::Atom && a.kind != SynKind::Number)
            err(a, "action parameters must be variables or constants");
        if (c.args.size() == 2) effect(c.args[1], head_scope(c.args[0]));
        return;
      case domain::ClauseKind::Poss:
        return poss(c);
      case domain::ClauseKind::Initially:
        return initially(c);
      case domain::ClauseKind::InitialBelief:
        return program(c.args[0], {});
      case domain::ClauseKind::Process:
        return program(c.args[1], {});
      case domain::ClauseKind::Query:
        return query(c.args[1]);
      case domain::ClauseKind::Observable: {
        const SynTerm& f = c.args[0];
        if ((f.kind == SynKind::Atom || f.kind == SynKind::Compound) && !fluent(f) && !fluent_other_arity(f.name, 999))
          err(f, "observable/1 names undefined fluent " + q(f.name) + support::did_you_mean(f.name, fluent_names(d)));
        return;
      }
      case domain::ClauseKind::Fluent:
        for (auto& a : c.args[0].args) {
          if (a.kind == SynKind::Atom) {
            if (a.name != "bool" && a.name != "number" && a.name != "any" && !d.domains.count(ast::sym(a.name)))
              err(a, "undefined domain " + q(a.name) + " for a fluent argument" +
                         support::did_you_mean(a.name, domain_names(d)));
          } else if (a.kind != SynKind::List && a.kind != SynKind::Var) {
            err(a, "a fluent argument is declared by a domain name or a list of constants");
          }
        }
        return;
      case domain::ClauseKind::Domain:
      case domain::ClauseKind::Param:
      case domain::ClauseKind::Include:
        return;  // checked by the loader (and params.cpp)
    }
  }

  void poss(const SynTerm& c) {
    const SynTerm& h = c.args[0];
    if (h.kind == SynKind::Atom || h.kind == SynKind::Compound) {
      ast::Sym s = ast::sym(h.name);
      uint32_t a = static_cast<uint32_t>(h.args.size());
      if (!d.action(s, a)) {
        bool other = false;
        for (auto& [k, ad] : d.actions)
          if (ad.name == s) {
            err(h, "action " + q(h.name) + " takes " + arguments(ad.arity) + ", not " + std::to_string(a));
            other = true;
            break;
          }
        if (!other) {
          std::vector<std::string> actions;
          for (auto& [k, ad] : d.actions) actions.push_back(ast::sym_name(ad.name));
          std::sort(actions.begin(), actions.end());
          err(h, d.is_builtin_action(s, a) ? "poss/2 for the built-in action " + q(sig_text(s, a)) + " is not supported"
                                           : "poss/2 for undefined action " + q(sig_text(s, a)) +
                                                 support::did_you_mean(h.name, actions));
        }
      }
    }
    formula(c.args[1], head_scope(h));
  }

  // The fluent of an initially/2 clause (its values: values_pass.cpp).
  void initially(const SynTerm& c) {
    const SynTerm& f = c.args[0];
    const FluentDecl* fd = fluent(f);
    if (!fd) {
      if (f.kind == SynKind::Atom || f.kind == SynKind::Compound) {
        if (!fluent_arity(f)) undefined_fluent(f);
      } else {
        err(f, "initially/2 expects a fluent, got " + q(text(f)));
      }
      return;
    }
    if (f.name == "start" && fd->builtin) err(f, "'start' is always 0 initially");
    for (auto& a : f.args) value(a, {});
    const SynTerm& v = c.args[1];
    if (v.kind == SynKind::List && !v.args.empty() && is_op(v.args[0], ":", 2)) {
      for (auto& e : v.args)
        if (!is_op(e, ":", 2)) err(e, "expected 'Weight : Value' in an initial distribution");
    }
  }
};

}  // namespace

void names_clause(const domain::Domain& d, const SynTerm& clause, support::Diagnostics& diags) {
  NamesPass{d, diags}.clause(clause);
}

void names_program(const domain::Domain& d, const SynTerm& program, support::Diagnostics& diags) {
  NamesPass{d, diags}.program(program, {});
}

void names_expression(const domain::Domain& d, const SynTerm& t, bool as_formula, support::Diagnostics& diags) {
  NamesPass p{d, diags};
  if (as_formula || is_formula_term(d, t))
    p.formula(t, {});
  else
    p.value(t, {});
}

void names_query(const domain::Domain& d, const SynTerm& t, support::Diagnostics& diags) { NamesPass{d, diags}.query(t); }

}  // namespace pg::check
