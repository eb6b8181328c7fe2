#include "domain/domain.hpp"

#include "domain/clause_kinds.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "ast/occurrence.hpp"
#include "ast/printer.hpp"
#include "ast/subst.hpp"
#include "grammar/parser.hpp"

namespace pg {
const std::vector<std::pair<std::string_view, std::string_view>>& stdlib_sources();
}

namespace pg::domain {

using ast::Kind;
using ast::Op;
using syntax::SynKind;
using syntax::SynTerm;

std::string sig_text(Sym name, uint32_t arity) { return ast::sym_name(name) + "/" + std::to_string(arity); }

Domain::Domain() : zero_(ast::number(Num(0))) { add_builtins(); }

void Domain::add_builtins() {
  auto add = [&](const char* n, uint32_t arity, FluentType ty) {
    FluentDecl f;
    f.name = ast::sym(n);
    f.arity = arity;
    f.type = ty;
    f.observable = true;
    f.builtin = true;
    declare_fluent(f);
  };
  add("start", 0, FluentType::Number);
  add("reg", 1, FluentType::Any);
}

void Domain::declare_fluent(const FluentDecl& f) {
  fluents_[sig(f.name, f.arity)] = f;
  if (f.name >= fluent_names_.size()) fluent_names_.resize(f.name + 1);
  NameInfo& n = fluent_names_[f.name];
  if (n.count == 0 || (n.count == 1 && n.arity == f.arity)) {
    n = NameInfo{1, f.arity, f.type};
  } else {
    n.count = 2;
  }
}

const FluentDecl* Domain::fluent(Sym name, uint32_t arity) const {
  if (name >= fluent_names_.size()) return nullptr;
  const NameInfo& n = fluent_names_[name];
  if (n.count == 0 || (n.count == 1 && n.arity != arity)) return nullptr;
  auto it = fluents_.find(sig(name, arity));
  return it == fluents_.end() ? nullptr : &it->second;
}
const ActionDecl* Domain::action(Sym name, uint32_t arity) const {
  auto it = actions.find(sig(name, arity));
  return it == actions.end() ? nullptr : &it->second;
}
const ProcDecl* Domain::proc(Sym name, uint32_t arity) const {
  auto it = procs.find(sig(name, arity));
  return it == procs.end() ? nullptr : &it->second;
}

bool Domain::is_builtin_action(Sym name, uint32_t arity) const {
  const std::string& s = ast::sym_name(name);
  if (arity == 0) return s == "tossHead" || s == "tossTail";
  if (arity == 1) return s == "tUpdate" || s == "set" || s == "clip";
  if (arity == 2) return s == "send" || s == "reply" || s == "assign";
  return false;
}

T Domain::default_value(T key) const {
  const ast::Names& n = ast::names();
  FluentType type;
  const NameInfo* info = key->name < fluent_names_.size() ? &fluent_names_[key->name] : nullptr;
  if (info && info->count == 1) {
    if (info->arity != key->arity) return n.t_nil;
    type = info->type;
  } else {
    const FluentDecl* f = fluent(key->name, key->arity);
    if (!f) return n.t_nil;
    type = f->type;
  }
  switch (type) {
    case FluentType::Bool:
      return n.t_false;
    case FluentType::Number:
      return zero_;
    case FluentType::Enum:
    case FluentType::Any:
      return n.t_nil;
  }
  return n.t_nil;
}

DomainElems Domain::domain_elems(T d) const {
  std::vector<T> out;
  if (d->is_atom()) {
    auto it = domains.find(d->name);
    if (it != domains.end()) return DomainElems(&it->second);
    if (d->op == Op::Nil) return DomainElems(std::move(out));
    // (made here, not in the constructor: interning true and false there
    // would change the order in which terms are made, so their ids, and with
    // them the order of time points' roots and --stats)
    if (ast::sym_name(d->name) == "bool") return DomainElems(std::vector<T>{ast::names().t_true, ast::names().t_false});
    return DomainElems();
  }
  if (ast::list_elems(d, out)) return DomainElems(std::move(out));
  return DomainElems();
}

void Domain::mark_observable(T o) {
  for (auto& [k, f] : fluents_)
    if (f.name == o->name && (o->is_atom() || f.arity == o->arity)) f.observable = true;
}

bool Domain::observable(T key) const {
  const FluentDecl* f = fluent(key->name, key->arity);
  return f && f->observable;
}

namespace {

// The value of a number literal; a located error (and 0) when it is malformed
// or out of range.
Num lower_number(const SynTerm& s, support::Diagnostics& diags) {
  std::string why;
  auto n = Num::parse(s.name, &why);
  if (n) return *n;
  std::string shown = s.name.size() > 40 ? s.name.substr(0, 40) + "..." : s.name;
  diags.error(s.loc, "number '" + shown + "' " + why);
  return Num(0);
}

// Lowers s; `read` collects (term, location) of everything read since the
// enclosing statement, which becomes that statement's record of where its
// subterms are (ast/occurrence.hpp).
bool is_arith(ast::Op op) {
  switch (op) {
    case ast::Op::Add: case ast::Op::Sub: case ast::Op::Mul: case ast::Op::Div: case ast::Op::Minus:
      return true;
    case ast::Op::User: case ast::Op::Nil: case ast::Op::Cons: case ast::Op::Test:
    case ast::Op::If: case ast::Op::While: case ast::Op::Prob: case ast::Op::WithPol:
    case ast::Op::Conc: case ast::Op::Let: case ast::Op::Foreach: case ast::Op::Print:
    case ast::Op::Solve: case ast::Op::Solving: case ast::Op::Ndet: case ast::Op::PickBest:
    case ast::Op::True: case ast::Op::False: case ast::Op::And: case ast::Op::Or:
    case ast::Op::Neg: case ast::Op::Implies: case ast::Op::Equiv: case ast::Op::Eq:
    case ast::Op::Neq: case ast::Op::Lt: case ast::Op::Le: case ast::Op::Gt: case ast::Op::Ge:
    case ast::Op::Some: case ast::Op::All: case ast::Op::Bel: case ast::Op::BTest:
    case ast::Op::Colon: case ast::Op::Assign: case ast::Op::Start: case ast::Op::Reg:
    case ast::Op::Send: case ast::Op::Reply: case ast::Op::TUpdate: case ast::Op::TossHead:
    case ast::Op::TossTail: case ast::Op::SetF: case ast::Op::ClipF: case ast::Op::AssignF:
      break;
  }
  return false;
}

template <bool Located>
T lower_term(const SynTerm& s, support::Diagnostics& diags, std::vector<std::pair<T, support::Loc>>& read) {
  T r = nullptr;
  switch (s.kind) {
    case SynKind::Atom:
      r = s.name == "[]" ? ast::names().t_nil : ast::atom(s.name);
      break;
    case SynKind::Var:
      r = ast::var(ast::sym(s.name));
      break;
    case SynKind::Number: {
      r = ast::number(lower_number(s, diags));
      break;
    }
    case SynKind::String:
      r = ast::string(s.name);
      break;
    case SynKind::Compound: {
      if (s.name == "-" && s.args.size() == 1 && s.args[0].kind == SynKind::Number) {
        r = ast::number(-lower_number(s.args[0], diags));
        break;
      }
      std::vector<T> args;
      args.reserve(s.args.size());
      std::vector<std::pair<T, support::Loc>> inner;
      for (auto& a : s.args) args.push_back(lower_term<Located>(a, diags, inner));
      r = ast::compound(ast::sym(s.name), args);
      if (Located && ast::is_statement_op(r->op)) {
        uint32_t occ = ast::new_occurrence(s.loc);
        r = ast::with_occurrence(r, occ);
        for (auto& [t, l] : inner) ast::note_subterm(occ, t, l);
      } else {
        read.insert(read.end(), inner.begin(), inner.end());
      }
      break;
    }
    case SynKind::List: {
      std::vector<T> elems;
      elems.reserve(s.args.size());
      for (auto& a : s.args) elems.push_back(lower_term<Located>(a, diags, read));
      r = ast::list(elems);
      break;
    }
  }
  ast::set_loc(r, s.loc);
  if (Located) read.emplace_back(r, s.loc);
  return r;
}

T lower_rec(const SynTerm& s, support::Diagnostics& diags, std::vector<std::pair<T, support::Loc>>& read) {
  return lower_term<true>(s, diags, read);
}
T lower_plain(const SynTerm& s, support::Diagnostics& diags, std::vector<std::pair<T, support::Loc>>& read) {
  return lower_term<false>(s, diags, read);
}

FluentType type_of(const Domain& d, T ty, std::vector<T>& values, bool& ok) {
  ok = true;
  if (ty->is_atom()) {
    const std::string& s = ast::sym_name(ty->name);
    if (s == "number") return FluentType::Number;
    if (s == "bool") return FluentType::Bool;
    if (s == "any") return FluentType::Any;
    auto it = d.domains.find(ty->name);
    if (it != d.domains.end()) {
      values = it->second;
      return FluentType::Enum;
    }
    ok = false;
    return FluentType::Any;
  }
  if (ast::list_elems(ty, values)) return FluentType::Enum;
  ok = false;
  return FluentType::Any;
}

struct Loader {
  Domain& d;
  support::Diagnostics& diags;
  const LoadOptions& opt;
  std::vector<std::string>* redefined;
  std::string base_dir;
  int include_depth;
  bool stdlib = false;

  void redef(const std::string& what, Loc old_loc, Loc new_loc, bool old_from_stdlib) {
    if (old_from_stdlib && !stdlib) return;  // user definitions override the prelude
    if (opt.allow_redefine) {
      if (redefined) redefined->push_back(what);
      return;
    }
    diags.error(new_loc, "duplicate definition of " + what);
    if (old_loc.known()) diags.note(old_loc, "first defined here");
  }

  void clause(const SynTerm& s) {
    std::vector<std::pair<T, support::Loc>> read;
    T t = lower_rec(s, diags, read);
    Loc loc = s.loc;
    std::string f = t->is_atom() || t->is_compound() ? ast::sym_name(t->name) : "";
    uint32_t n = t->arity;
    auto bad = [&](const std::string& msg) { diags.error(loc, msg); };
    if (!(t->is_atom() || t->is_compound())) {
      bad("a clause must be a declaration such as proc(Name, Body), not '" + ast::show(t) + "'");
      return;
    }
    auto kind = clause_kind(f, n);
    if (!kind) {
      bad("unknown clause '" + sig_text(t->name, n) + "': expected " + clause_kind_list());
      return;
    }
    switch (*kind) {
    case ClauseKind::Domain: {
      T name = t->arg(0);
      std::vector<T> elems;
      if (!name->is_atom() || !ast::list_elems(t->arg(1), elems)) {
        bad("domain/2 expects an atom and a list of constants: domain(widget, [w1, w2])");
        return;
      }
      if (d.domains.count(name->name) && !opt.allow_redefine) {
        diags.error(loc, "duplicate definition of domain '" + ast::sym_name(name->name) + "'");
      }
      d.domains[name->name] = elems;
      d.domain_locs[name->name] = loc;
      break;
    }
    case ClauseKind::Fluent: {
      T head = t->arg(0);
      if (!(head->is_atom() || head->is_compound()) || head->op == Op::Cons) {
        bad("fluent/1 expects a fluent name or name(Domain, ...)");
        return;
      }
      FluentDecl fd;
      fd.name = head->name;
      fd.arity = head->arity;
      for (T a : head->args()) fd.param_domains.push_back(a);
      fd.loc = loc;
      fd.syn = &s;
      if (n == 2) {
        bool ok;
        fd.type = type_of(d, t->arg(1), fd.values, ok);
        if (!ok)
          diags.error(s.args[1].loc, "unknown fluent type '" + ast::show(t->arg(1)) +
                                         "': expected number, bool, a domain name or a list of constants");
      }
      uint64_t k = sig(fd.name, fd.arity);
      auto it = d.fluents().find(k);
      if (it != d.fluents().end()) {
        if (it->second.builtin) {
          bad("'" + sig_text(fd.name, fd.arity) + "' is a built-in fluent and cannot be redeclared");
          return;
        }
        redef("fluent '" + sig_text(fd.name, fd.arity) + "'", it->second.loc, loc, false);
        fd.observable = it->second.observable;
      }
      d.declare_fluent(fd);
      break;
    }
    case ClauseKind::Observable: {
      d.observable_decls.push_back({t->arg(0), loc});
      break;
    }
    case ClauseKind::Action: {
      T head = t->arg(0);
      if (!(head->is_atom() || head->is_compound()) || head->op == Op::Cons) {
        bad("action/1 expects an action name or name(Arg, ...)");
        return;
      }
      ActionDecl ad;
      ad.name = head->name;
      ad.arity = head->arity;
      ad.head = head;
      ad.effects = n == 2 ? t->arg(1) : ast::names().t_nil;
      ad.loc = loc;
      ad.syn = &s;
      if (d.is_builtin_action(ad.name, ad.arity)) {
        bad("'" + sig_text(ad.name, ad.arity) + "' is a built-in action and cannot be redeclared");
        return;
      }
      uint64_t k = sig(ad.name, ad.arity);
      auto it = d.actions.find(k);
      if (it != d.actions.end()) redef("action '" + sig_text(ad.name, ad.arity) + "'", it->second.loc, loc, false);
      d.actions[k] = ad;
      break;
    }
    case ClauseKind::Poss: {
      T head = t->arg(0);
      if (!(head->is_atom() || head->is_compound())) {
        bad("poss/2 expects an action and a condition");
        return;
      }
      d.poss[sig(head->name, head->arity)].push_back(PossDecl{head, t->arg(1), loc});
      break;
    }
    case ClauseKind::Initially: {
      InitDecl in;
      in.fluent = t->arg(0);
      in.loc = loc;
      in.syn = &s;
      std::vector<T> elems;
      T v = t->arg(1);
      if (v->op == Op::Cons && ast::list_elems(v, elems) && !elems.empty() && elems[0]->op == Op::Colon) {
        for (T e : elems) {
          // A weight may be arithmetic on numbers (1 - prior, with a param).
          if (e->op == Op::Colon) e = ast::compound(e->name, {ast::fold(e->arg(0)), e->arg(1)});
          if (e->op != Op::Colon || !e->arg(0)->is_num()) {
            diags.error(ast::loc_of(e).known() ? ast::loc_of(e) : loc,
                        "initial distribution entries must be 'Weight : Value', got '" + ast::show(e) + "'");
            return;
          }
          in.dist.push_back({e->arg(0)->num, e->arg(1)});
        }
      } else {
        in.dist.push_back({Num(1), v});
      }
      d.inits.push_back(in);
      break;
    }
    case ClauseKind::InitialBelief: {
      d.initial_beliefs.push_back({t->arg(0), loc});
      break;
    }
    case ClauseKind::Proc: {
      T head = t->arg(0);
      if (!(head->is_atom() || head->is_compound()) || head->op == Op::Cons) {
        bad("proc/2 expects a procedure head name or name(X, ...) and a body");
        return;
      }
      ProcDecl pd;
      pd.name = head->name;
      pd.arity = head->arity;
      pd.head = head;
      pd.body = t->arg(1);
      pd.loc = loc;
      pd.from_stdlib = stdlib;
      pd.syn = &s;
      for (size_t i = 0; i < head->arity; ++i) {
        T a = head->arg(i);
        if (!a->is_var()) {
          diags.error(s.args[0].args[i].loc, "procedure parameters must be variables, got '" + ast::show(a) + "'");
          return;
        }
        pd.params.push_back(a->name);
      }
      uint64_t k = sig(pd.name, pd.arity);
      auto it = d.procs.find(k);
      if (it != d.procs.end())
        redef("procedure '" + sig_text(pd.name, pd.arity) + "'", it->second.loc, loc, it->second.from_stdlib);
      d.procs[k] = pd;
      break;
    }
    case ClauseKind::Process: {
      if (!t->arg(0)->is_atom()) {
        bad("process/2 expects a process name (an atom) and its model program");
        return;
      }
      for (auto& p : d.processes)
        if (p.name == t->arg(0)) {
          redef("process '" + ast::show(p.name) + "'", p.loc, loc, false);
          p.model = t->arg(1);
          p.loc = loc;
          return;
        }
      d.processes.push_back(ProcessDecl{t->arg(0), t->arg(1), loc});
      break;
    }
    case ClauseKind::Query: {
      T name = t->arg(0);
      if (!name->is_atom()) {
        bad("query/2 expects a query name (an atom) and a formula or numeric expression");
        return;
      }
      for (auto& q : d.queries)
        if (q.name == ast::sym_name(name->name)) {
          redef("query '" + q.name + "'", q.loc, loc, false);
          q.expr = t->arg(1);
          q.loc = loc;
          return;
        }
      d.queries.push_back(QueryDecl{ast::sym_name(name->name), t->arg(1), loc});
      break;
    }
    case ClauseKind::Param: {
      // declared (and substituted) by apply_params before the clauses are lowered
      break;
    }
    case ClauseKind::Include: {
      T p = t->arg(0);
      if (!(p->is_atom() || p->kind == Kind::String)) {
        bad("include/1 expects a file name in quotes: include('other.pg')");
        return;
      }
      if (include_depth > 32) {
        bad("includes nested too deeply (more than 32 levels; an include cycle?)");
        return;
      }
      std::filesystem::path path(ast::sym_name(p->name));
      if (path.is_relative() && !base_dir.empty()) path = std::filesystem::path(base_dir) / path;
      std::error_code ec;
      if (std::filesystem::is_directory(path, ec)) {
        diags.error(s.args[0].loc, "cannot include '" + path.string() + "': it is a directory");
        return;
      }
      if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
        // A device or FIFO (/dev/zero, /dev/stdin) would never end or block.
        diags.error(s.args[0].loc, "cannot include '" + path.string() + "': not a regular file");
        return;
      }
      std::string canon = std::filesystem::weakly_canonical(path, ec).string();
      if (!ec && !d.files.insert(canon).second) return;  // already read
      std::ifstream in(path, std::ios::binary);
      if (!in) {
        diags.error(s.args[0].loc, "cannot read included file '" + path.string() + "'");
        return;
      }
      std::stringstream ss;
      ss << in.rdbuf();
      uint32_t id = support::sources().add(path.string(), path.string(), ss.str());
      auto cl = syntax::parse_file(id, diags);
      load_clauses(d, std::move(cl), path.parent_path().string(), diags, opt, redefined, include_depth + 1);
      break;
    }
    }
  }
};

}  // namespace

T lower(const SynTerm& s, support::Diagnostics& diags) {
  std::vector<std::pair<T, support::Loc>> read;
  return lower_plain(s, diags, read);
}

T lower_located(const SynTerm& s, support::Diagnostics& diags) {
  std::vector<std::pair<T, support::Loc>> read;
  T t = lower_rec(s, diags, read);
  // A formula or expression on its own (a query, a watch) is an occurrence
  // of its own, the context of the mistakes found in it at run time. Not a
  // compound of the user's (a fluent key, an action, a call: its identity
  // matters) nor a built-in action.
  bool own = t->is_compound() && !t->occ && (ast::is_formula_op(t->op) || t->op == ast::Op::Bel || is_arith(t->op));
  if (!own) return t;
  uint32_t occ = ast::new_occurrence(s.loc);
  for (auto& [x, l] : read) ast::note_subterm(occ, x, l);
  return ast::with_occurrence(t, occ);
}

void load_clauses(Domain& d, std::vector<SynTerm> clauses, const std::string& base_dir, support::Diagnostics& diags,
                  const LoadOptions& opt, std::vector<std::string>* redefined, int include_depth) {
  Loader l{d, diags, opt, redefined, base_dir, include_depth};
  apply_params(d, clauses, diags);
  for (auto& c : clauses) {
    d.clauses.push_back(std::make_unique<SynTerm>(std::move(c)));
    const SynTerm& s = *d.clauses.back();
    l.stdlib = s.loc.known() && support::sources().get(s.loc.file).name.rfind("<stdlib>/", 0) == 0;
    l.clause(s);
  }
  // Observable declarations apply to fluents declared anywhere.
  for (auto& [o, loc] : d.observable_decls) d.mark_observable(o);
}

bool load_text(Domain& d, const std::string& name, const std::string& text, support::Diagnostics& diags,
               const LoadOptions& opt, std::vector<std::string>* redefined) {
  size_t before = diags.error_count();
  uint32_t id = support::sources().add(name, name, text);
  auto cl = syntax::parse_file(id, diags);
  std::string dir = std::filesystem::path(name).parent_path().string();
  load_clauses(d, std::move(cl), dir, diags, opt, redefined);
  return diags.error_count() == before;
}

bool load_file(Domain& d, const std::string& path, support::Diagnostics& diags, const LoadOptions& opt) {
  std::string text;
  if (path == "-") {
    std::stringstream ss;
    ss << std::cin.rdbuf();
    text = ss.str();
  } else {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
      diags.error({}, "cannot read '" + path + "': is a directory");
      return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      diags.error({}, "cannot read '" + path + "': " + (std::filesystem::exists(path, ec) ? "permission denied" : "no such file"));
      return false;
    }
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  if (path != "-") {
    std::error_code ec;
    std::string canon = std::filesystem::weakly_canonical(path, ec).string();
    if (!ec) d.files.insert(canon);
  }
  return load_text(d, path == "-" ? "<stdin>" : path, text, diags, opt);
}

void load_stdlib(Domain& d, support::Diagnostics& diags) {
  for (auto& [name, text] : stdlib_sources()) {
    uint32_t id = support::sources().add(std::string(name), "", std::string(text));
    auto cl = syntax::parse_file(id, diags);
    LoadOptions o;
    load_clauses(d, std::move(cl), "", diags, o);
  }
}

void finish(Domain& d) {
  // $kernelDispatch: if reg(fork) = P1 then [reply(fork,nil), withPol(M1, kernelProc)] else ...
  const ast::Names& n = ast::names();
  T reg_fork = ast::compound(n.reg, {ast::atom(n.fork)});
  T reset = ast::compound(n.reply, {ast::atom(n.fork), n.t_nil});
  T kernel = ast::atom(n.kernel);
  T body = ast::list(std::vector<T>{reset, kernel});
  for (size_t i = d.processes.size(); i-- > 0;) {
    auto& p = d.processes[i];
    T cond = ast::compound("=", {reg_fork, p.name});
    T then = ast::list(std::vector<T>{reset, ast::compound("withPol", {p.model, kernel})});
    body = ast::compound("if", {cond, then, body});
  }
  ProcDecl pd;
  pd.name = n.kernel_dispatch;
  pd.arity = 0;
  pd.head = ast::atom(n.kernel_dispatch);
  pd.body = body;
  pd.from_stdlib = true;
  d.procs[sig(pd.name, 0)] = pd;
}

}  // namespace pg::domain
