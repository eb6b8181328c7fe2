#include "cli/repl_clauses.hpp"

#include <algorithm>

namespace pg::cli::repl {

using syntax::SynKind;
using syntax::SynTerm;

std::optional<ClauseKind> clause_kind(const SynTerm& c) {
  if (c.kind != SynKind::Compound) return std::nullopt;
  return domain::clause_kind(c.name, c.args.size());
}

std::string not_typable(ClauseKind k) {
  switch (k) {
    case ClauseKind::Param:
      return "a parameter (param/2) can only be declared in a file: its value is substituted as the file loads; "
             "declare it in the file and :reload";
    case ClauseKind::Domain:
    case ClauseKind::Fluent:
    case ClauseKind::Observable:
    case ClauseKind::Action:
    case ClauseKind::Poss:
    case ClauseKind::Initially:
    case ClauseKind::InitialBelief:
    case ClauseKind::Proc:
    case ClauseKind::Process:
    case ClauseKind::Query:
    case ClauseKind::Include:
      return "";
  }
  return "";
}

bool defines(ClauseKind k) {
  switch (k) {
    case ClauseKind::Domain:
    case ClauseKind::Fluent:
    case ClauseKind::Action:
    case ClauseKind::Proc:
    case ClauseKind::Process:
    case ClauseKind::Query:
    case ClauseKind::Param:
      return true;
    case ClauseKind::Observable:
    case ClauseKind::Poss:
    case ClauseKind::Initially:
    case ClauseKind::InitialBelief:
    case ClauseKind::Include:
      return false;
  }
  return false;
}

std::string head_sig(const SynTerm& h) {
  size_t n = h.kind == SynKind::Compound ? h.args.size() : 0;
  return h.name + "/" + std::to_string(n);
}

Declared declared(const SynTerm& c, ClauseKind k) {
  const SynTerm& a = c.args[0];
  Declared dc{k, "", a.name, false};
  switch (k) {
    case ClauseKind::Proc: dc.what = "procedure '" + head_sig(a) + "'"; break;
    case ClauseKind::Fluent: dc.what = "fluent '" + head_sig(a) + "'"; break;
    case ClauseKind::Action: dc.what = "action '" + head_sig(a) + "'"; break;
    case ClauseKind::Process: dc.what = "process '" + a.name + "'"; break;
    case ClauseKind::Query: dc.what = "query '" + a.name + "'"; break;
    case ClauseKind::Domain: dc.what = "domain '" + a.name + "'"; break;
    case ClauseKind::Poss: dc.what = "a precondition of '" + head_sig(a) + "'"; break;
    case ClauseKind::Initially: dc.what = "an initial value of '" + a.name + "'"; break;
    case ClauseKind::Observable: dc.what = "observable '" + a.name + "'"; break;
    case ClauseKind::InitialBelief: dc.what = "an initial belief"; break;
    case ClauseKind::Include: dc.what = "included '" + a.name + "'"; break;
    case ClauseKind::Param: dc.what = "parameter '" + a.name + "'"; break;
  }
  return dc;
}

void mark_domain_redefinitions(std::vector<Declared>& ds, const domain::Domain& current) {
  for (Declared& dc : ds)
    if (dc.kind == ClauseKind::Domain && current.domains.count(ast::sym(dc.name))) dc.redefines = true;
}

std::string declared_message(const Declared& dc, const std::vector<std::string>& redefined) {
  if (!defines(dc.kind)) return "added " + dc.what;
  bool re = dc.redefines || std::find(redefined.begin(), redefined.end(), dc.what) != redefined.end();
  return (re ? "redefined " : "defined ") + dc.what;
}

}  // namespace pg::cli::repl
