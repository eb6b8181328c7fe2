#include "domain/params.hpp"

#include <algorithm>
#include <set>

#include "domain/clause_kinds.hpp"
#include "domain/domain.hpp"
#include "support/suggest.hpp"

namespace pg::domain {

using syntax::SynKind;
using syntax::SynTerm;

bool param_is_number(const SynTerm& v) {
  if (v.kind == SynKind::Number) return true;
  if (v.kind != SynKind::Compound) return false;
  static const std::set<std::string> ops = {"+", "-", "*", "/"};
  if (!ops.count(v.name) || v.args.empty() || v.args.size() > 2 || (v.args.size() == 1 && v.name != "-")) return false;
  return std::all_of(v.args.begin(), v.args.end(), [](const SynTerm& a) { return param_is_number(a); });
}

std::string param_text(const SynTerm& v) {
  switch (v.kind) {
    case SynKind::Atom:
    case SynKind::Number:
    case SynKind::Var:
      return v.name;
    case SynKind::String:
      return "\"" + v.name + "\"";
    case SynKind::List:
    case SynKind::Compound:
      break;
  }
  if (v.kind == SynKind::Compound && v.args.size() == 1) return v.name + param_text(v.args[0]);
  if (v.kind == SynKind::Compound && v.args.size() == 2) return param_text(v.args[0]) + v.name + param_text(v.args[1]);
  return v.name;
}

namespace {

bool valid_value(const SynTerm& v) { return param_is_number(v) || (v.kind == SynKind::Atom && v.name != "[]"); }

// The domain a constant belongs to (true/false: "bool"), or "".
std::string domain_of(const Domain& d, const std::string& c) {
  if (c == "true" || c == "false") return "bool";
  for (auto& [name, elems] : d.domains)
    for (ast::T e : elems)
      if (e->is_atom() && ast::sym_name(e->name) == c) return ast::sym_name(name);
  return "";
}

// An override must have the default's type: a number for a number, a
// constant for a constant (its domain is checked after loading).
void check_override(const ParamDecl& p, const SynTerm& ov, support::Diagnostics& diags) {
  bool swept = ov.loc.known() && support::sources().get(ov.loc.file).name == "<sweep>";
  std::string where = (swept ? "--sweep " : "--set ") + p.name + "=" + param_text(ov);
  if (!valid_value(ov)) {
    diags.error(ov.loc, where + ": a parameter's value must be a number or a constant");
    return;
  }
  bool num = param_is_number(p.default_value);
  if (num != param_is_number(ov)) {
    diags.error(ov.loc, where + ": parameter '" + p.name + "' is " + (num ? "a number" : "a constant") +
                            " (default " + param_text(p.default_value) + "), not " +
                            (num ? "the constant '" + param_text(ov) + "'" : "a number"));
    return;
  }
}

// After loading (the domains are known): a constant override must belong to
// the domain of the default.
void check_domain_of(const Domain& d, const ParamDecl& p, support::Diagnostics& diags) {
  const SynTerm& ov = p.value;
  if (!p.overridden || param_is_number(p.default_value)) return;
  bool swept = ov.loc.known() && support::sources().get(ov.loc.file).name == "<sweep>";
  std::string where = (swept ? "--sweep " : "--set ") + p.name + "=" + param_text(ov);
  std::string dom = domain_of(d, p.default_value.name);
  if (!dom.empty() && domain_of(d, ov.name) != dom)
    diags.error(ov.loc, where + ": parameter '" + p.name + "' takes a value of " +
                            (dom == "bool" ? std::string("bool (true or false)") : "domain '" + dom + "'") +
                            " (default " + p.default_value.name + "), not '" + ov.name + "'");
}

void relocate(SynTerm& t, support::Loc loc) {
  t.loc = loc;
  for (auto& a : t.args) relocate(a, loc);
}

}  // namespace

void substitute_params(const Domain& d, SynTerm& t) {
  if (d.params.empty()) return;
  if (t.kind == SynKind::Atom && !t.quoted) {
    auto it = d.params.find(t.name);
    if (it == d.params.end()) return;
    support::Loc loc = t.loc;
    t = it->second.value;
    relocate(t, loc);
    return;
  }
  for (auto& a : t.args) substitute_params(d, a);
}

void apply_params(Domain& d, std::vector<SynTerm>& clauses, support::Diagnostics& diags) {
  for (auto& c : clauses) {
    if (c.kind != SynKind::Compound || c.name != "param" || c.args.size() != 2) continue;
    if (c.args[0].kind != SynKind::Atom || !valid_value(c.args[1])) {
      diags.error(c.loc, "param/2 expects a name (an atom) and a default value (a number or a constant): "
                         "param(accuracy, 0.9)");
      continue;
    }
    const std::string& name = c.args[0].name;
    if (d.params.count(name)) {
      diags.error(c.args[0].loc, "duplicate definition of parameter '" + name + "'");
      if (d.params[name].loc.known()) diags.note(d.params[name].loc, "first defined here");
      continue;
    }
    ParamDecl p;
    p.name = name;
    p.default_value = c.args[1];
    p.value = c.args[1];
    p.loc = c.loc;
    auto ov = d.param_overrides.find(name);
    if (ov != d.param_overrides.end()) {
      size_t before = diags.error_count();
      check_override(p, ov->second, diags);
      if (diags.error_count() == before) {
        p.value = ov->second;
        p.overridden = true;
      }
    }
    d.params.emplace(name, std::move(p));
  }
  if (d.params.empty()) return;
  // Declaration names (the first argument) and domain lists are not values.
  for (auto& c : clauses) {
    if (c.kind != SynKind::Compound || c.name == "param" || c.name == "domain") continue;
    auto kind = clause_kind(c.name, c.args.size());
    for (size_t i = kind && clause_kind_info(*kind).names_first ? 1 : 0; i < c.args.size(); ++i)
      substitute_params(d, c.args[i]);
  }
}

void check_params(const Domain& d, support::Diagnostics& diags) {
  std::vector<std::string> names;
  for (auto& [n, p] : d.params) names.push_back(n);
  for (auto& [n, v] : d.param_overrides) {
    if (d.params.count(n)) continue;
    std::string near = support::closest_name(n, names);
    bool swept = v.loc.known() && support::sources().get(v.loc.file).name == "<sweep>";
    diags.error(v.loc, (swept ? "--sweep " : "--set ") + n + "=" + param_text(v) + ": no parameter '" + n + "' is declared" +
                           (near.empty() ? std::string(" (declare it with param(" + n + ", Default))")
                                         : "; did you mean '" + near + "'?"));
  }
  for (auto& [n, p] : d.params) {
    check_domain_of(d, p, diags);
    ast::Sym s = ast::sym(n);
    std::string clash = d.fluent(s, 0) ? "fluent" : d.action(s, 0) || d.is_builtin_action(s, 0) ? "action"
                        : d.proc(s, 0)                                                       ? "procedure"
                        : d.domains.count(s)                                                 ? "domain"
                                                                                             : "";
    if (!clash.empty()) diags.error(p.loc, "parameter '" + n + "' has the name of a " + clash);
  }
}

}  // namespace pg::domain
