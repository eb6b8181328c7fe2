#include "check/checker.hpp"

#include <set>
#include <unordered_set>

#include "ast/printer.hpp"

namespace pg::check {

using domain::Domain;
using domain::FluentDecl;
using domain::FluentType;
using domain::sig;
using domain::sig_text;
using syntax::SynKind;
using syntax::SynTerm;
using Scope = std::vector<std::string>;
using ast::Sym;
using ast::T;

namespace {

std::string q(const std::string& s) { return "'" + s + "'"; }

bool is_op(const SynTerm& t, const char* name, size_t arity) {
  return t.kind == SynKind::Compound && t.name == name && t.args.size() == arity;
}

bool in_scope(const Scope& sc, const std::string& v) {
  for (auto& x : sc)
    if (x == v) return true;
  return false;
}

// A short source form of a syntax term for messages.
std::string text(const SynTerm& t) {
  switch (t.kind) {
    case SynKind::Atom:
      return t.name;
    case SynKind::Var:
    case SynKind::Number:
      return t.name;
    case SynKind::String:
      return "\"" + t.name + "\"";
    case SynKind::List: {
      std::string s = "[";
      for (size_t i = 0; i < t.args.size(); ++i) s += (i ? "," : "") + text(t.args[i]);
      return s + "]";
    }
    case SynKind::Compound: {
      if (t.name == "-" && t.args.size() == 1 && t.args[0].kind == SynKind::Number) return "-" + t.args[0].name;
      if (t.args.size() == 2 && !std::isalpha(static_cast<unsigned char>(t.name[0])))
        return text(t.args[0]) + (t.name == "v" ? " v " : t.name) + text(t.args[1]);
      std::string s = t.name + "(";
      for (size_t i = 0; i < t.args.size(); ++i) s += (i ? "," : "") + text(t.args[i]);
      return s + ")";
    }
  }
  return "";
}

// A number written as a literal or as arithmetic on literals (1 - 0.3, which
// is what `1 - prior` becomes with a param).
std::optional<support::Num> const_number(const SynTerm& t) {
  if (t.kind == SynKind::Number) return support::Num::parse(t.name);
  if (is_op(t, "-", 1)) {
    auto n = const_number(t.args[0]);
    if (n) return -*n;
    return std::nullopt;
  }
  if (t.kind == SynKind::Compound && t.args.size() == 2 && (t.name == "+" || t.name == "-" || t.name == "*" || t.name == "/")) {
    auto a = const_number(t.args[0]), b = const_number(t.args[1]);
    if (!a || !b) return std::nullopt;
    if (t.name == "+") return *a + *b;
    if (t.name == "-") return *a - *b;
    if (t.name == "*") return *a * *b;
    if (b->is_zero()) return std::nullopt;
    return *a / *b;
  }
  return std::nullopt;
}

struct Checker {
  const Domain& d;
  support::Diagnostics& diags;
  bool rp = false;              // GOLOG_rp restrictions active for the current walk
  std::string rp_where;         // "main program" etc.
  std::set<uint64_t> rp_seen;   // procedures already checked under rp

  void err(const SynTerm& t, const std::string& msg) { diags.error(t.loc, msg); }

  const FluentDecl* fluent_of(const SynTerm& t) {
    if (t.kind != SynKind::Atom && t.kind != SynKind::Compound) return nullptr;
    return d.fluent(ast::sym(t.name), static_cast<uint32_t>(t.args.size()));
  }

  // Any fluent of this name with another arity (for arity messages).
  const FluentDecl* fluent_other_arity(const std::string& name, size_t arity) {
    for (auto& [k, f] : d.fluents)
      if (ast::sym_name(f.name) == name && f.arity != arity) return &f;
    return nullptr;
  }

  bool is_builtin_action(const SynTerm& t) {
    return (t.kind == SynKind::Atom || t.kind == SynKind::Compound) &&
           d.is_builtin_action(ast::sym(t.name), static_cast<uint32_t>(t.args.size()));
  }

  // ---- values
  void value(const SynTerm& t, const Scope& sc) {
    switch (t.kind) {
      case SynKind::Number:
      case SynKind::String:
        return;
      case SynKind::Var:
        if (!in_scope(sc, t.name) && t.name != "_") err(t, "unbound variable " + q(t.name));
        return;
      case SynKind::List:
        for (auto& a : t.args) value(a, sc);
        return;
      case SynKind::Atom:
        if (rp) {
          const FluentDecl* f = fluent_of(t);
          if (f && !f->observable)
            err(t, "the " + rp_where + " may test only observable fluents, constants and beliefs, but " + q(t.name) +
                       " is not observable (declare it with observable(" + t.name + ") if it is)");
        }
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
    if (n == ":=" && ar == 2) {
      err(t, "':=' is only allowed in the effect list of an action declaration");
      return;
    }
    if (is_formula_syn(t)) {
      formula(t, sc);
      return;
    }
    if (n == "bel" && ar == 1) {
      belief_formula(t.args[0], sc);
      return;
    }
    const FluentDecl* f = fluent_of(t);
    if (f) {
      if (rp && !f->observable)
        err(t, "the " + rp_where + " may test only observable fluents, constants and beliefs, but " + q(text(t)) +
                   " is not observable");
      for (auto& a : t.args) value(a, sc);
      return;
    }
    if (const FluentDecl* o = fluent_other_arity(n, ar)) {
      err(t, "fluent " + q(n) + " takes " + std::to_string(o->arity) + " argument" + (o->arity == 1 ? "" : "s") +
                 ", not " + std::to_string(ar));
      return;
    }
    for (auto& a : t.args) value(a, sc);  // a constructor term
  }

  // A query: given(Q, G) (G a formula), dist(E), a formula or a value.
  void query(const SynTerm& e) {
    if (is_op(e, "given", 2)) {
      query(e.args[0]);
      formula(e.args[1], {});
    } else if (is_op(e, "dist", 1)) {
      query(e.args[0]);
    } else if (is_formula_syn(e) || (fluent_of(e) && (fluent_of(e)->type == FluentType::Bool))) {
      formula(e, {});
    } else {
      value(e, {});
    }
  }

  bool is_formula_syn(const SynTerm& t) {
    if (t.kind == SynKind::Atom) return t.name == "true" || t.name == "false";
    if (t.kind != SynKind::Compound) return false;
    static const std::set<std::string> ops2 = {"&", "v", "=>", "<=>", "=", "\\=", "!=", "<", "=<", "<=", ">", ">=", "some", "all", "btest"};
    if (t.args.size() == 2 && ops2.count(t.name)) return true;
    if (t.args.size() == 1 && (t.name == "neg" || t.name == "not")) return true;
    if (t.args.size() >= 2 && (t.name == "and" || t.name == "or")) return true;
    return false;
  }

  void belief_formula(const SynTerm& f, const Scope& sc) {
    bool saved = rp;
    rp = false;  // inside bel/btest anything may be asked
    formula(f, sc);
    rp = saved;
  }

  void check_enum(const SynTerm& fl, const SynTerm& v) {
    const FluentDecl* f = fluent_of(fl);
    if (!f || f->type != FluentType::Enum) {
      if (f && f->type == FluentType::Number && (v.kind == SynKind::Atom) && v.name != "nil" && !fluent_of(v))
        err(v, "value " + q(v.name) + " is not a number, but fluent " + q(text(fl)) + " is numeric");
      return;
    }
    if (v.kind != SynKind::Atom || fluent_of(v)) return;
    if (v.name == "nil" || v.name == "[]") return;
    for (T x : f->values)
      if (x->is_atom() && ast::sym_name(x->name) == v.name) return;
    std::string dom;
    for (size_t i = 0; i < f->values.size(); ++i) dom += (i ? ", " : "") + ast::show(f->values[i]);
    err(v, "value " + q(v.name) + " is outside the domain of fluent " + q(text(fl)) + " [" + dom + "]");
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
        err(t, q(text(t)) + " is not a formula");
        return;
      case SynKind::Atom: {
        if (t.name == "true" || t.name == "false") return;
        const FluentDecl* f = fluent_of(t);
        if (!f) {
          if (fluent_other_arity(t.name, 0))
            err(t, "fluent " + q(t.name) + " takes " + std::to_string(fluent_other_arity(t.name, 0)->arity) +
                       (fluent_other_arity(t.name, 0)->arity == 1 ? " argument" : " arguments") + ", not 0");
          else
            err(t, "undefined fluent " + q(t.name));
          return;
        }
        if (f->type != FluentType::Bool && f->type != FluentType::Any)
          err(t, "fluent " + q(t.name) + " is not boolean; compare it with a value (e.g. " + t.name + " = ...)");
        value(t, sc);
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
    if ((n == "neg" || n == "not") && ar == 1) {
      formula(t.args[0], sc);
      return;
    }
    if ((n == "=" || n == "\\=" || n == "!=" || n == "<" || n == "=<" || n == "<=" || n == ">" || n == ">=") && ar == 2) {
      value(t.args[0], sc);
      value(t.args[1], sc);
      if (n == "=" || n == "\\=" || n == "!=") {
        check_enum(t.args[0], t.args[1]);
        check_enum(t.args[1], t.args[0]);
      }
      return;
    }
    if (n == ":=" && ar == 2) {
      err(t, "':=' is only allowed in the effect list of an action declaration");
      return;
    }
    if ((n == "some" || n == "all") && ar == 2) {
      const SynTerm& b = t.args[0];
      Scope inner = sc;
      if (b.kind == SynKind::Var && n == "some") {
        inner.push_back(b.name);
        if (!binds_btest(t.args[1], b.name))
          err(b, "variable " + q(b.name) + " has no domain: write some(" + b.name + " : Domain, F), or bind it with a conjunct btest(F, " + b.name + ")");
        formula(t.args[1], inner);
        return;
      }
      if (!is_op(b, ":", 2) || b.args[0].kind != SynKind::Var) {
        err(b, "expected '" + n + "(X : Domain, Formula)'");
        return;
      }
      domain_ref(b.args[1], sc);
      inner.push_back(b.args[0].name);
      formula(t.args[1], inner);
      return;
    }
    if (n == "btest" && ar == 2) {
      belief_formula(t.args[0], sc);
      if (t.args[1].kind != SynKind::Var) value(t.args[1], sc);
      else if (!in_scope(sc, t.args[1].name)) err(t.args[1], "unbound variable " + q(t.args[1].name));
      return;
    }
    if (n == "bel" && ar == 1) {
      err(t, "bel(F) is a number; compare it, e.g. bel(F) >= 0.9");
      return;
    }
    const FluentDecl* f = fluent_of(t);
    if (f) {
      if (f->type != FluentType::Bool && f->type != FluentType::Any)
        err(t, "fluent " + q(text(t)) + " is not boolean; compare it with a value");
      value(t, sc);
      return;
    }
    if (const FluentDecl* o = fluent_other_arity(n, ar)) {
      err(t, "fluent " + q(n) + " takes " + std::to_string(o->arity) + " argument" + (o->arity == 1 ? "" : "s") +
                 ", not " + std::to_string(ar));
      return;
    }
    err(t, "undefined fluent " + q(n + "/" + std::to_string(ar)));
  }

  bool binds_btest(const SynTerm& f, const std::string& v) {
    if (is_op(f, "btest", 2) && f.args[1].kind == SynKind::Var && f.args[1].name == v) return true;
    if ((is_op(f, "&", 2)) || (f.kind == SynKind::Compound && f.name == "and"))
      for (auto& a : f.args)
        if (binds_btest(a, v)) return true;
    return false;
  }

  void domain_ref(const SynTerm& dref, const Scope& sc) {
    if (dref.kind == SynKind::List) {
      for (auto& a : dref.args) value(a, sc);
      return;
    }
    if (dref.kind == SynKind::Atom) {
      if (dref.name == "bool" || dref.name == "[]" || dref.name == "nil") return;
      if (!d.domains.count(ast::sym(dref.name))) err(dref, "undefined domain " + q(dref.name));
      return;
    }
    if (dref.kind == SynKind::Var) {
      if (!in_scope(sc, dref.name)) err(dref, "unbound variable " + q(dref.name));
      return;
    }
    err(dref, "expected a domain name or a list, got " + q(text(dref)));
  }

  // ---- programs
  void program(const SynTerm& t, const Scope& sc) {
    switch (t.kind) {
      case SynKind::Var:
        if (!in_scope(sc, t.name)) err(t, "unbound variable " + q(t.name));
        return;
      case SynKind::Number:
      case SynKind::String:
        err(t, q(text(t)) + " is not a program");
        return;
      case SynKind::List:
        for (auto& a : t.args) program(a, sc);
        return;
      case SynKind::Atom:
      case SynKind::Compound:
        break;
    }
    const std::string& n = t.name;
    size_t ar = t.args.size();
    if (t.kind == SynKind::Atom && (n == "nil" || n == "[]")) return;
    if (n == "?" && ar == 1) return test(t.args[0], sc);
    if (n == "if" && (ar == 2 || ar == 3)) {
      test(t.args[0], sc);
      for (size_t i = 1; i < ar; ++i) program(t.args[i], sc);
      return;
    }
    if (n == "while" && ar == 2) {
      test(t.args[0], sc);
      program(t.args[1], sc);
      return;
    }
    if (n == "prob" && (ar == 2 || ar == 3)) {
      auto c = const_number(t.args[0]);
      if (c && (c->sign() < 0 || *c > support::Num(1)))
        err(t.args[0], "probability " + text(t.args[0]) + " is outside [0,1]");
      else if (!c)
        test_value(t.args[0], sc);
      for (size_t i = 1; i < ar; ++i) program(t.args[i], sc);
      return;
    }
    if ((n == "withPol" || n == "conc") && ar == 2) {
      program(t.args[0], sc);
      program(t.args[1], sc);
      return;
    }
    if (n == "let" && ar == 2) {
      const SynTerm& b = t.args[0];
      if (!is_op(b, "=", 2) || b.args[0].kind != SynKind::Var) {
        err(b, "expected 'let(X = Expression, Program)'");
        return;
      }
      test_value(b.args[1], sc);
      Scope inner = sc;
      inner.push_back(b.args[0].name);
      program(t.args[1], inner);
      return;
    }
    if (n == "foreach" && ar == 2) {
      const SynTerm& b = t.args[0];
      if (!is_op(b, ":", 2) || b.args[0].kind != SynKind::Var) {
        err(b, "expected 'foreach(X : Domain, Program)'");
        return;
      }
      domain_ref(b.args[1], sc);
      Scope inner = sc;
      inner.push_back(b.args[0].name);
      program(t.args[1], inner);
      return;
    }
    if (n == "print" && ar == 1) {
      any_term(t.args[0], sc);
      return;
    }
    if (n == "solve" && ar == 3) {  // LANGUAGE.md §8; where it may appear: solve_check.cpp
      program(t.args[0], sc);
      auto h = const_number(t.args[1]);
      if (h && h->sign() < 0) err(t.args[1], "the horizon " + text(t.args[1]) + " of 'solve' must be >= 0");
      if (!h) test_value(t.args[1], sc);
      bool saved = rp;
      rp = false;  // U is evaluated in each hypothesised world state, like a query
      if (is_formula_syn(t.args[2]) || (fluent_of(t.args[2]) && fluent_of(t.args[2])->type == FluentType::Bool))
        err(t.args[2], "the utility " + q(text(t.args[2])) + " of 'solve' must be a numeric expression, not a formula");
      else
        value(t.args[2], sc);
      rp = saved;
      return;
    }
    if (n == "ndet" && (ar == 1 || ar == 2)) {
      if (ar == 1 && t.args[0].kind == SynKind::Atom && (t.args[0].name == "[]" || t.args[0].name == "nil"))
        return err(t, "'ndet' needs at least one option");
      if (ar == 1 && t.args[0].kind != SynKind::List) return err(t.args[0], "expected ndet([P1, ..., Pn]) or ndet(P1, P2)");
      if (ar == 1 && t.args[0].args.empty()) return err(t, "'ndet' needs at least one option");
      for (auto& a : ar == 1 ? t.args[0].args : t.args) program(a, sc);
      return;
    }
    if (n == "pickBest" && ar == 2) {
      const SynTerm& b = t.args[0];
      if (!is_op(b, ":", 2) || b.args[0].kind != SynKind::Var) {
        err(b, "expected 'pickBest(X : Domain, Program)'");
        return;
      }
      domain_ref(b.args[1], sc);
      Scope inner = sc;
      inner.push_back(b.args[0].name);
      program(t.args[1], inner);
      return;
    }
    if (n == ":=" && ar == 2) {
      err(t, "':=' is only allowed in the effect list of an action declaration; in a program use assign(F, V)");
      return;
    }
    if (is_builtin_action(t)) return builtin_action(t, sc);
    Sym s = ast::sym(n);
    uint32_t a = static_cast<uint32_t>(ar);
    if (const auto* ad = d.action(s, a)) {
      for (auto& x : t.args) test_value(x, sc);
      if (rp) rp_action(t, *ad);
      return;
    }
    if (const auto* pd = d.proc(s, a)) {
      for (auto& x : t.args) any_term(x, sc);
      if (rp) rp_proc(*pd);
      return;
    }
    // Arity mistakes, then undefined names.
    for (auto& [k, pd] : d.procs)
      if (pd.name == s)
        return err(t, "procedure " + q(n) + " takes " + std::to_string(pd.arity) + " argument" +
                          (pd.arity == 1 ? "" : "s") + ", not " + std::to_string(ar));
    for (auto& [k, ad] : d.actions)
      if (ad.name == s)
        return err(t, "action " + q(n) + " takes " + std::to_string(ad.arity) + " argument" +
                          (ad.arity == 1 ? "" : "s") + ", not " + std::to_string(ar));
    for (const char* b : {"send", "reply", "tUpdate", "set", "clip", "assign"})
      if (n == b) return err(t, "built-in action " + q(n) + " takes " + (n == "tUpdate" || n == "set" || n == "clip" ? "1 argument" : "2 arguments") + ", not " + std::to_string(ar));
    if (fluent_of(t)) return err(t, q(text(t)) + " is a fluent, not a program; to wait for it write ?(" + text(t) + ")");
    err(t, "undefined procedure or action " + q(sig_text(s, a)));
  }

  void test(const SynTerm& f, const Scope& sc) { formula(f, sc); }
  void test_value(const SynTerm& v, const Scope& sc) { value(v, sc); }

  void any_term(const SynTerm& t, const Scope& sc) {
    if (t.kind == SynKind::Var) {
      if (!in_scope(sc, t.name)) err(t, "unbound variable " + q(t.name));
      return;
    }
    for (auto& a : t.args) any_term(a, sc);
  }

  void fluent_ref(const SynTerm& f, const Scope& sc, bool relational) {
    const FluentDecl* fd = fluent_of(f);
    if (!fd) {
      if (f.kind == SynKind::Var) {
        if (!in_scope(sc, f.name)) err(f, "unbound variable " + q(f.name));
        return;
      }
      if (const FluentDecl* o = fluent_other_arity(f.name, f.args.size()))
        return err(f, "fluent " + q(f.name) + " takes " + std::to_string(o->arity) + " argument" +
                          (o->arity == 1 ? "" : "s") + ", not " + std::to_string(f.args.size()));
      return err(f, "undefined fluent " + q(f.kind == SynKind::Compound ? sig_text(ast::sym(f.name), static_cast<uint32_t>(f.args.size())) : text(f)));
    }
    if (fd->builtin && f.name == "start") err(f, "'start' changes only through tUpdate(T)");
    if (relational && fd->type != FluentType::Bool) err(f, "set/clip need a boolean fluent, but " + q(text(f)) + " is not boolean");
    bool saved = rp;
    rp = false;
    for (auto& a : f.args) value(a, sc);
    rp = saved;
    if (rp && !fd->observable)
      err(f, "the " + rp_where + " may execute only actions that change observable fluents, but " + q(text(f)) +
                 " is not observable");
  }

  void builtin_action(const SynTerm& t, const Scope& sc) {
    const std::string& n = t.name;
    if (n == "set" || n == "clip") return fluent_ref(t.args[0], sc, true);
    if (n == "assign") {
      fluent_ref(t.args[0], sc, false);
      value(t.args[1], sc);
      check_enum(t.args[0], t.args[1]);
      return;
    }
    for (auto& a : t.args) value(a, sc);
  }

  void rp_action(const SynTerm& at, const domain::ActionDecl& ad) {
    // Effects may only change observable fluents.
    std::vector<const SynTerm*> stack;
    if (ad.syn && ad.syn->args.size() == 2) stack.push_back(&ad.syn->args[1]);
    while (!stack.empty()) {
      const SynTerm* e = stack.back();
      stack.pop_back();
      if (is_op(*e, ":=", 2)) {
        const FluentDecl* f = fluent_of(e->args[0]);
        if (f && !f->observable)
          err(at, "the " + rp_where + " may execute only actions that change observable fluents, but " + q(text(at)) +
                      " changes " + q(text(e->args[0])));
      } else {
        for (auto& a : e->args) stack.push_back(&a);
      }
    }
  }

  void rp_proc(const domain::ProcDecl& pd) {
    if (pd.from_stdlib || !pd.syn) return;
    if (!rp_seen.insert(sig(pd.name, pd.arity)).second) return;
    Scope sc;
    for (Sym p : pd.params) sc.push_back(ast::sym_name(p));
    // Only the rp-specific problems: ordinary ones are reported by the main walk.
    support::Diagnostics tmp;
    Checker sub{d, tmp, true, rp_where, {}};
    sub.rp_seen = rp_seen;
    sub.program(pd.syn->args[1], sc);
    rp_seen = sub.rp_seen;
    for (auto& dg : tmp.all())
      if (dg.message.find("observable") != std::string::npos) diags.add(dg.severity, dg.loc, dg.message);
  }

  // ---- effects
  void effect(const SynTerm& e, const Scope& sc) {
    if (e.kind == SynKind::List) {
      for (auto& a : e.args) effect(a, sc);
      return;
    }
    if (e.kind == SynKind::Atom && (e.name == "nil" || e.name == "[]")) return;
    if (is_op(e, ":=", 2)) {
      const SynTerm& f = e.args[0];
      fluent_ref(f, sc, false);
      if (fluent_of(f) && f.name == "start") return;
      value(e.args[1], sc);
      check_enum(f, e.args[1]);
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
  void clause(const SynTerm& c) {
    if (c.kind != SynKind::Compound) return;  // reported by the loader
    const std::string& n = c.name;
    size_t ar = c.args.size();
    auto head_scope = [&](const SynTerm& h) {
      Scope sc;
      for (auto& a : h.args)
        if (a.kind == SynKind::Var) sc.push_back(a.name);
      return sc;
    };
    if (n == "proc" && ar == 2) {
      program(c.args[1], head_scope(c.args[0]));
    } else if (n == "action" && ar == 2) {
      Scope sc = head_scope(c.args[0]);
      for (auto& a : c.args[0].args)
        if (a.kind != SynKind::Var && a.kind != SynKind::Atom && a.kind != SynKind::Number)
          err(a, "action parameters must be variables or constants");
      effect(c.args[1], sc);
    } else if (n == "poss" && ar == 2) {
      const SynTerm& h = c.args[0];
      if (h.kind == SynKind::Atom || h.kind == SynKind::Compound) {
        Sym s = ast::sym(h.name);
        uint32_t a = static_cast<uint32_t>(h.args.size());
        if (!d.action(s, a)) {
          bool other = false;
          for (auto& [k, ad] : d.actions)
            if (ad.name == s) {
              err(h, "action " + q(h.name) + " takes " + std::to_string(ad.arity) + " argument" + (ad.arity == 1 ? "" : "s") + ", not " + std::to_string(a));
              other = true;
              break;
            }
          if (!other) err(h, d.is_builtin_action(s, a) ? "poss/2 for the built-in action " + q(sig_text(s, a)) + " is not supported" : "poss/2 for undefined action " + q(sig_text(s, a)));
        }
      }
      formula(c.args[1], head_scope(h));
    } else if (n == "initially" && ar == 2) {
      initially(c);
    } else if (n == "initial_belief" && ar == 1) {
      program(c.args[0], {});
    } else if (n == "process" && ar == 2) {
      program(c.args[1], {});
    } else if (n == "query" && ar == 2) {
      query(c.args[1]);
    } else if (n == "observable" && ar == 1) {
      const SynTerm& f = c.args[0];
      if ((f.kind == SynKind::Atom || f.kind == SynKind::Compound) && !fluent_of(f) && !fluent_other_arity(f.name, 999))
        err(f, "observable/1 names undefined fluent " + q(f.name));
    } else if (n == "fluent" && (ar == 1 || ar == 2)) {
      for (auto& a : c.args[0].args) {
        if (a.kind == SynKind::Atom) {
          if (a.name != "bool" && a.name != "number" && a.name != "any" && !d.domains.count(ast::sym(a.name)))
            err(a, "undefined domain " + q(a.name) + " for a fluent argument");
        } else if (a.kind != SynKind::List && a.kind != SynKind::Var) {
          err(a, "a fluent argument is declared by a domain name or a list of constants");
        }
      }
    }
  }

  void initially(const SynTerm& c) {
    const SynTerm& f = c.args[0];
    const FluentDecl* fd = fluent_of(f);
    if (!fd) {
      if (f.kind == SynKind::Atom || f.kind == SynKind::Compound) {
        if (const FluentDecl* o = fluent_other_arity(f.name, f.args.size()))
          err(f, "fluent " + q(f.name) + " takes " + std::to_string(o->arity) + " argument" + (o->arity == 1 ? "" : "s") + ", not " + std::to_string(f.args.size()));
        else
          err(f, "undefined fluent " + q(f.args.empty() ? f.name : sig_text(ast::sym(f.name), static_cast<uint32_t>(f.args.size()))));
      } else {
        err(f, "initially/2 expects a fluent, got " + q(text(f)));
      }
      return;
    }
    if (f.name == "start" && fd->builtin) err(f, "'start' is always 0 initially");
    for (auto& a : f.args) value(a, {});
    const SynTerm& v = c.args[1];
    if (v.kind == SynKind::List && !v.args.empty() && is_op(v.args[0], ":", 2)) {
      bool any_pos = false;
      for (auto& e : v.args) {
        if (!is_op(e, ":", 2)) {
          err(e, "expected 'Weight : Value' in an initial distribution");
          continue;
        }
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
};

void collect_belief_use(const Domain& d, T t, std::unordered_set<T>& seen, bool& found) {
  if (found || !seen.insert(t).second) return;
  if (t->op == ast::Op::Bel || t->op == ast::Op::BTest || t->op == ast::Op::Solve) {  // solve decides from beliefs
    found = true;
    return;
  }
  if ((t->is_atom() || t->is_compound()) && t->op == ast::Op::User) {
    if (auto* p = d.proc(t->name, t->arity)) collect_belief_use(d, p->body, seen, found);
  }
  for (T a : t->args()) collect_belief_use(d, a, seen, found);
}

}  // namespace

bool uses_belief(const Domain& d, const std::string& main) {
  const auto* p = d.proc(ast::sym(main), 0);
  if (!p) return false;
  std::unordered_set<T> seen;
  bool found = false;
  collect_belief_use(d, p->body, seen, found);
  return found;
}

bool is_formula(const Domain& d, T t) {
  if (t->op == ast::Op::True || t->op == ast::Op::False || ast::is_formula_op(t->op)) return true;
  if (t->is_atom() || t->is_compound()) {
    const auto* f = d.fluent(t->name, t->arity);
    return f && f->type == FluentType::Bool;
  }
  return false;
}

void check_domain(const Domain& d, support::Diagnostics& diags, const CheckOptions& opt) {
  size_t before = diags.error_count();
  domain::check_params(d, diags);
  if (diags.error_count() > before) return;  // a bad --set: its consequences are not worth reporting
  Checker c{d, diags, false, "", {}};
  for (auto& cl : d.clauses) {
    if (cl->loc.known() && support::sources().get(cl->loc.file).name.rfind("<stdlib>/", 0) == 0) continue;
    c.clause(*cl);
  }
  check_solve(d, opt.main, diags);
  const auto* mainp = d.proc(ast::sym(opt.main), 0);
  if (!mainp) {
    if (opt.require_main) diags.error({}, "no main program: define proc(" + opt.main + ", ...) or give --main NAME");
    return;
  }
  bool rp = opt.rp == CheckOptions::Rp::On ||
            (opt.rp == CheckOptions::Rp::Auto && (d.has_processes() || uses_belief(d, opt.main))) ||
            (opt.rp == CheckOptions::Rp::Belief && uses_belief(d, opt.main));
  if (rp && mainp->syn) {
    support::Diagnostics tmp;
    Checker r{d, tmp, true, "GOLOG_rp main program '" + opt.main + "'", {}};
    r.rp_seen.insert(sig(mainp->name, 0));
    r.program(mainp->syn->args[1], {});
    for (auto& dg : tmp.all())
      if (dg.message.find("observable") != std::string::npos) diags.add(dg.severity, dg.loc, dg.message);
  }
}

void check_expression(const Domain& d, const SynTerm& t, support::Diagnostics& diags) {
  Checker c{d, diags, false, "", {}};
  if (c.is_formula_syn(t) || (c.fluent_of(t) && c.fluent_of(t)->type == FluentType::Bool))
    c.formula(t, {});
  else
    c.value(t, {});
}

void check_query(const Domain& d, const SynTerm& t, support::Diagnostics& diags) {
  Checker c{d, diags, false, "", {}};
  c.query(t);
}

void check_program_term(const Domain& d, const SynTerm& t, bool rp, support::Diagnostics& diags) {
  Checker c{d, diags, false, "", {}};
  c.program(t, {});
  check_solve_program(d, t, diags);
  if (rp) {
    support::Diagnostics tmp;
    Checker r{d, tmp, true, "GOLOG_rp program", {}};
    r.program(t, {});
    for (auto& dg : tmp.all())
      if (dg.message.find("observable") != std::string::npos) diags.add(dg.severity, dg.loc, dg.message);
  }
}

}  // namespace pg::check
