// Terms given outside the files (--query, --watch, --truth, the REPL's
// arguments): the names and values passes on one term, and what each
// option needs of its term, so that every mistake is found before anything
// runs and is located in the option's text.
#include <algorithm>

#include "ast/printer.hpp"
#include "check/checker.hpp"
#include "check/passes.hpp"
#include "check/syntax_util.hpp"
#include "support/suggest.hpp"

namespace pg::check {

using domain::FluentType;
using syntax::SynKind;
using syntax::SynTerm;

namespace {

// A name that can be neither a fluent nor a constant in an option's term:
// an atom alone (or the core of dist/given) that no fluent declares.
bool lone_unknown_atom(const domain::Domain& d, const SynTerm& t) {
  return t.kind == SynKind::Atom && !t.quoted && t.name != "true" && t.name != "false" && !fluent_of(d, t);
}

// "unknown name 'delivred': not a query/2 name or a fluent (did you mean 'delivered'?)".
void unknown_query_name(const domain::Domain& d, const SynTerm& t, support::Diagnostics& diags) {
  std::vector<std::string> names = fluent_names(d);
  for (auto& qd : d.queries) names.push_back(qd.name);
  std::sort(names.begin(), names.end());
  diags.error(t.loc, "unknown name " + q(t.name) + ": not a query/2 name or a fluent" + support::did_you_mean(t.name, names));
}

// The core expression of a query (inside dist and given).
const SynTerm& query_core(const SynTerm& t) {
  if (is_op(t, "dist", 1) || is_op(t, "given", 2)) return query_core(t.args[0]);
  return t;
}

}  // namespace

void check_expression(const domain::Domain& d, const SynTerm& t, support::Diagnostics& diags) {
  names_expression(d, t, false, diags);
  values_term(d, t, diags);
}

void check_query(const domain::Domain& d, const SynTerm& t, support::Diagnostics& diags) {
  const SynTerm& core = query_core(t);
  if (lone_unknown_atom(d, core)) return unknown_query_name(d, core, diags);
  names_query(d, t, diags);
  values_term(d, t, diags);
}

void check_watch(const domain::Domain& d, const SynTerm& t, support::Diagnostics& diags) {
  bool unknown = (t.kind == SynKind::Atom || t.kind == SynKind::Compound) && !fluent_of(d, t) && !is_formula_syn(t) &&
                 !const_number(t) && !(t.name == "bel" && t.args.size() == 1) &&
                 !((t.name == "+" || t.name == "-" || t.name == "*" || t.name == "/") && !t.args.empty());
  if (!is_formula_term(d, t) && !unknown) {
    check_expression(d, t, diags);
    diags.error(t.loc, "--watch needs a formula (its belief is printed), but " + q(text(t)) + " is not one");
    return;
  }
  names_expression(d, t, true, diags);  // an unknown name: an undefined fluent (did you mean ...?)
  values_term(d, t, diags);
}

void check_truth(const domain::Domain& d, const SynTerm& t, support::Diagnostics& diags) {
  if (!is_op(t, "=", 2) || (t.args[0].kind != SynKind::Atom && t.args[0].kind != SynKind::Compound)) {
    diags.error(t.loc, "--truth expects fluent=value pairs separated by commas, e.g. 'fl=true,pa=false'");
    return;
  }
  const SynTerm& f = t.args[0];
  const SynTerm& v = t.args[1];
  const domain::FluentDecl* fd = fluent_of(d, f);
  if (!fd) {
    std::string arity;
    for (auto& [k, o] : d.fluents())
      if (ast::sym_name(o.name) == f.name) arity = " (fluent " + q(f.name) + " takes " + arguments(o.arity) + ")";
    diags.error(f.loc, "unknown fluent " + q(f.args.empty() ? f.name : domain::sig_text(ast::sym(f.name), static_cast<uint32_t>(f.args.size()))) +
                           (arity.empty() ? support::did_you_mean(f.name, fluent_names(d)) : arity));
    return;
  }
  for (auto& a : f.args) check_expression(d, a, diags);
  std::string pair = "--truth " + text(f) + "=" + text(v);
  switch (fd->type) {
    case FluentType::Bool:
      if (!(v.kind == SynKind::Atom && (v.name == "true" || v.name == "false")))
        diags.error(v.loc, pair + ": fluent " + q(text(f)) + " is boolean: its value is true or false, not " + q(text(v)));
      return;
    case FluentType::Number:
      if (!const_number(v))
        diags.error(v.loc, pair + ": fluent " + q(text(f)) + " is numeric: its value is a number, not " + q(text(v)));
      return;
    case FluentType::Enum: {
      std::string dom;
      bool found = false;
      for (size_t i = 0; i < fd->values.size(); ++i) {
        std::string e = ast::show(fd->values[i]);
        dom += (i ? ", " : "") + e;
        if (e == text(v)) found = true;
      }
      if (!found)
        diags.error(v.loc, pair + ": " + q(text(v)) + " is not a value of fluent " + q(text(f)) + " (its values: " + dom + ")");
      return;
    }
    case FluentType::Any:
      check_expression(d, v, diags);
      return;
  }
}

}  // namespace pg::check
