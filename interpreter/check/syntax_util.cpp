#include "check/syntax_util.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "support/source.hpp"

namespace pg::check {

using syntax::SynKind;
using syntax::SynTerm;

std::string q(const std::string& s) { return "'" + s + "'"; }

bool is_op(const SynTerm& t, const char* name, size_t arity) {
  return t.kind == SynKind::Compound && t.name == name && t.args.size() == arity;
}

bool in_scope(const Scope& sc, const std::string& v) { return std::find(sc.begin(), sc.end(), v) != sc.end(); }

std::string text(const SynTerm& t) {
  switch (t.kind) {
    case SynKind::Atom:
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

std::optional<support::Num> const_number(const SynTerm& t) {
  if (t.kind == SynKind::Number) return support::Num::parse(t.name);
  if (is_op(t, "-", 1)) {
    auto n = const_number(t.args[0]);
    if (n) return -*n;
    return std::nullopt;
  }
  if (t.kind == SynKind::Compound && t.args.size() == 2 &&
      (t.name == "+" || t.name == "-" || t.name == "*" || t.name == "/")) {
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

bool is_formula_syn(const SynTerm& t) {
  if (t.kind == SynKind::Atom) return t.name == "true" || t.name == "false";
  if (t.kind != SynKind::Compound) return false;
  static const std::set<std::string> ops2 = {"&",  "v", "=>", "<=>", "=",    "\\=", "!=",  "<",
                                             "=<", "<=", ">", ">=",  "some", "all", "btest"};
  if (t.args.size() == 2 && ops2.count(t.name)) return true;
  if (t.args.size() == 1 && (t.name == "neg" || t.name == "not")) return true;
  if (t.args.size() >= 2 && (t.name == "and" || t.name == "or")) return true;
  return false;
}

const domain::FluentDecl* fluent_of(const domain::Domain& d, const SynTerm& t) {
  if (t.kind != SynKind::Atom && t.kind != SynKind::Compound) return nullptr;
  return d.fluent(ast::sym(t.name), static_cast<uint32_t>(t.args.size()));
}

bool is_formula_term(const domain::Domain& d, const SynTerm& t) {
  const domain::FluentDecl* f = fluent_of(d, t);
  return is_formula_syn(t) || (f && f->type == domain::FluentType::Bool);
}

bool is_nil(const SynTerm& t) { return t.kind == SynKind::Atom && (t.name == "nil" || t.name == "[]"); }

bool from_stdlib(const SynTerm& clause) {
  return clause.loc.known() && support::sources().get(clause.loc.file).name.rfind("<stdlib>/", 0) == 0;
}

std::string arguments(size_t n) { return std::to_string(n) + (n == 1 ? " argument" : " arguments"); }

namespace {

std::vector<std::string> sorted(std::set<std::string> s) { return {s.begin(), s.end()}; }

}  // namespace

std::vector<std::string> fluent_names(const domain::Domain& d) {
  std::set<std::string> s;
  for (auto& [k, f] : d.fluents()) s.insert(ast::sym_name(f.name));
  return sorted(std::move(s));
}

std::vector<std::string> program_names(const domain::Domain& d) {
  std::set<std::string> s = {"send", "reply", "tUpdate", "set", "clip", "assign", "print", "solve",
                             "prob", "while", "if",      "ndet", "conc", "withPol", "let", "foreach", "pickBest"};
  for (auto& [k, p] : d.procs)
    if (ast::sym_name(p.name).rfind('$', 0) != 0) s.insert(ast::sym_name(p.name));
  for (auto& [k, a] : d.actions) s.insert(ast::sym_name(a.name));
  return sorted(std::move(s));
}

std::vector<std::string> process_names(const domain::Domain& d) {
  std::set<std::string> s;
  for (auto& p : d.processes) s.insert(ast::sym_name(p.name->name));
  return sorted(std::move(s));
}

std::vector<std::string> domain_names(const domain::Domain& d) {
  std::set<std::string> s = {"bool"};
  for (auto& [n, e] : d.domains) s.insert(ast::sym_name(n));
  return sorted(std::move(s));
}

}  // namespace pg::check
