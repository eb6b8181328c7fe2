#include "cli/repl_project_options.hpp"

#include "ast/printer.hpp"
#include "check/checker.hpp"

namespace pg::cli::repl {

using syntax::SynKind;
using syntax::SynTerm;

namespace {

const char* kExpected = "expected horizon(T), max_steps(N), query(F) or explain";

bool bad(support::Diagnostics& diags, support::Loc loc, const std::string& msg) {
  diags.error(loc, msg);
  return false;
}

// Checks and lowers expression `arg`; null when that adds errors to `diags`.
ast::T lowered(const domain::Domain& d, const SynTerm& arg, support::Diagnostics& diags) {
  size_t before = diags.error_count();
  check::check_expression(d, arg, diags);
  ast::T t = domain::lower(arg, diags);
  return diags.error_count() == before ? t : nullptr;
}

bool read_horizon(const domain::Domain& d, semantics::Engine& e, semantics::State s, const support::Num& now,
                  const SynTerm& arg, ProjectOptions& out, support::Diagnostics& diags) {
  ast::T t = lowered(d, arg, diags);
  if (!t) return false;
  ast::T v = e.value(t, s);
  if (!v->is_num()) return bad(diags, arg.loc, "horizon(T) needs a time, got '" + ast::show(v) + "'");
  if (v->num < now)
    return bad(diags, arg.loc, "horizon(" + v->num.to_string() + ") is earlier than the current time t=" +
                                   now.to_string() + " (the horizon is a time, not a duration)");
  out.lim.horizon = v->num;
  return true;
}

bool read_max_steps(const SynTerm& arg, ProjectOptions& out, support::Diagnostics& diags) {
  bool digits = arg.kind == SynKind::Number && !arg.name.empty() && arg.name.size() <= 18 &&
                arg.name.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) return bad(diags, arg.loc, "max_steps(N) needs a non-negative integer N");
  out.lim.max_steps = std::stoull(arg.name);
  return true;
}

bool read_query(const domain::Domain& d, const SynTerm& arg, ProjectOptions& out, support::Diagnostics& diags) {
  if (arg.kind == SynKind::Atom)
    for (auto& q : d.queries)
      if (q.name == arg.name) {
        out.queries.push_back({q.name, q.expr});
        return true;
      }
  if (arg.kind == SynKind::Atom && !arg.quoted && arg.name != "true" && arg.name != "false" &&
      !d.fluent(ast::sym(arg.name), 0))
    return bad(diags, arg.loc, "query(F): '" + arg.name + "' is neither a query/2 name nor a fluent");
  ast::T t = lowered(d, arg, diags);
  if (!t) return false;
  out.queries.push_back({ast::show(t), t});
  return true;
}

}  // namespace

std::vector<projection::QuerySpec> domain_queries(const domain::Domain& d) {
  std::vector<projection::QuerySpec> qs;
  for (auto& q : d.queries) qs.push_back({q.name, q.expr});
  return qs;
}

bool read_project_options(const domain::Domain& d, semantics::Engine& e, semantics::State s, const support::Num& now,
                          const SynTerm& opts, ProjectOptions& out, support::Diagnostics& diags) {
  std::vector<const SynTerm*> items;
  if (opts.kind == SynKind::List) {
    for (auto& o : opts.args) items.push_back(&o);
  } else if (!(opts.kind == SynKind::Atom && !opts.quoted && opts.name == "[]")) {
    return bad(diags, opts.loc, "project(P, Options) needs a list of options, e.g. [horizon(30), query(fl)]");
  }
  bool queries = false, horizon = false, steps = false;
  for (const SynTerm* o : items) {
    bool unary = o->kind == SynKind::Compound && o->args.size() == 1;
    if (unary && o->name == "horizon") {
      if (horizon) return bad(diags, o->loc, "horizon(T) is given twice");
      horizon = true;
      if (!read_horizon(d, e, s, now, o->args[0], out, diags)) return false;
    } else if (unary && o->name == "max_steps") {
      if (steps) return bad(diags, o->loc, "max_steps(N) is given twice");
      steps = true;
      if (!read_max_steps(o->args[0], out, diags)) return false;
    } else if (o->kind == SynKind::Atom && !o->quoted && o->name == "explain") {
      out.lim.explain = true;  // where the mass that is not final went (CLI.md "Analysis")
    } else if (unary && o->name == "query") {
      if (!queries) out.queries.clear();
      queries = true;
      if (!read_query(d, o->args[0], out, diags)) return false;
    } else {
      std::string what = o->kind == SynKind::Compound ? o->name + "/" + std::to_string(o->args.size()) : o->name;
      return bad(diags, o->loc, "unknown option '" + what + "' of project(P, Options): " + kExpected);
    }
  }
  if (!queries) out.queries = domain_queries(d);
  return true;
}

}  // namespace pg::cli::repl
