#include "cli/repl_session.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <type_traits>
#include <unordered_set>

#include "ast/printer.hpp"
#include "check/checker.hpp"
#include "cli/json_number.hpp"
#include "cli/policy_output.hpp"
#include "cli/repl_display.hpp"
#include "cli/repl_model_change.hpp"
#include "cli/repl_project_options.hpp"
#include "cli/report_output.hpp"
#include "cli/run_output.hpp"
#include "grammar/parser.hpp"
#include "online/run.hpp"
#include "projection/closed_loop.hpp"
#include "projection/initial.hpp"
#include "projection/policy.hpp"
#include "projection/sampling.hpp"
#include "support/format.hpp"
#include "support/utf8.hpp"

#ifndef PGOLOG_VERSION
#define PGOLOG_VERSION "dev"
#endif

namespace pg::cli::repl {

using ast::Op;
using ast::T;
using support::Num;
using support::Rational;
using syntax::SynKind;
using syntax::SynTerm;


namespace {

enum class Cmd { Decl, Bel, Do, Observe, Time, Belief, Project, Run, Solve };

Cmd classify(const SynTerm& c) {
  if (c.kind == SynKind::Atom && !c.quoted && c.name == "belief") return Cmd::Belief;
  if (c.kind == SynKind::Compound && c.args.size() == 3 && c.name == "solve") return Cmd::Solve;
  if (c.kind == SynKind::Compound && c.args.size() == 2 && c.name == "project") return Cmd::Project;
  if (c.kind == SynKind::Compound && c.args.size() == 1) {
    if (c.name == "bel") return Cmd::Bel;
    if (c.name == "do") return Cmd::Do;
    if (c.name == "observe") return Cmd::Observe;
    if (c.name == "time") return Cmd::Time;
    if (c.name == "project") return Cmd::Project;
    if (c.name == "run") return Cmd::Run;
  }
  return Cmd::Decl;
}

bool known_declaration(const SynTerm& c) {
  if (c.kind != SynKind::Compound) return false;
  static const std::map<std::string, std::set<size_t>> k = {
      {"domain", {2}},  {"fluent", {1, 2}}, {"observable", {1}}, {"action", {1, 2}}, {"poss", {2}},
      {"initially", {2}}, {"initial_belief", {1}}, {"proc", {2}}, {"process", {2}}, {"query", {2}},
      {"include", {1}}};
  auto it = k.find(c.name);
  return it != k.end() && it->second.count(c.args.size());
}

std::string head_sig(const SynTerm& h) {
  size_t n = h.kind == SynKind::Compound ? h.args.size() : 0;
  return h.name + "/" + std::to_string(n);
}

// What a declaration defines, in the words the domain loader uses for
// redefinitions ("procedure 'p/0'"); `defines` false for additive clauses.
std::string describe(const SynTerm& c, bool& defines) {
  defines = true;
  const SynTerm& a = c.args[0];
  if (c.name == "proc") return "procedure '" + head_sig(a) + "'";
  if (c.name == "fluent") return "fluent '" + head_sig(a) + "'";
  if (c.name == "action") return "action '" + head_sig(a) + "'";
  if (c.name == "process") return "process '" + a.name + "'";
  if (c.name == "query") return "query '" + a.name + "'";
  if (c.name == "domain") return "domain '" + a.name + "'";
  defines = false;
  if (c.name == "poss") return "a precondition of '" + head_sig(a) + "'";
  if (c.name == "initially") return "an initial value of '" + a.name + "'";
  if (c.name == "observable") return "observable '" + a.name + "'";
  if (c.name == "initial_belief") return "an initial belief";
  return "included '" + a.name + "'";
}

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Whether program/formula t (transitively through procedures) uses bel/btest (or solve, which decides from beliefs).
bool uses_bel(const domain::Domain& d, T t, std::unordered_set<const domain::ProcDecl*>& seen) {
  if (t->op == Op::Bel || t->op == Op::BTest || t->op == Op::Solve) return true;
  if ((t->is_atom() || t->is_compound()) && t->op == Op::User) {
    const domain::ProcDecl* p = d.proc(t->name, t->arity);
    if (p && seen.insert(p).second && uses_bel(d, p->body, seen)) return true;
  }
  for (T a : t->args())
    if (uses_bel(d, a, seen)) return true;
  return false;
}

json value_json(T t) {
  if (t->is_num()) {
    return json_number(t->num);
  }
  if (t->op == Op::True) return true;
  if (t->op == Op::False) return false;
  if (t->op == Op::Nil) return nullptr;
  if (t->is_atom()) return ast::sym_name(t->name);
  return ast::show(t);
}

json time_json(const Num& t) {
  return json_number(t);
}

// `t` with the kernel's waiting loop (the body of kernelProc) shown as kernelProc.
T fold_kernel(T t, T kernel_body, T kernel) {
  if (t == kernel_body) return kernel;
  if (!t->is_compound() || t->ground == false) return t;
  std::vector<T> args;
  bool changed = false;
  for (T a : t->args()) {
    args.push_back(fold_kernel(a, kernel_body, kernel));
    changed |= args.back() != a;
  }
  return changed ? ast::compound(t->name, args) : t;
}

volatile std::sig_atomic_t g_child_running = 0;

// Runs f in a child process on a terminal, so that Ctrl-C (which reaches the
// whole foreground process group) ends the computation and not the session.
// f must not change the session. Returns f's result (false when interrupted).
template <class F>
bool guarded(bool interactive, F&& f) {
  if (!interactive) return f();
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  pid_t pid = fork();
  if (pid < 0) return f();
  if (pid == 0) {
    std::signal(SIGINT, SIG_DFL);
    bool ok = false;
    try {
      ok = f();
    } catch (...) {
      ok = false;
    }
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    _exit(ok ? 0 : 1);
  }
  g_child_running = 1;
  int status = 0;
  pid_t r;
  while ((r = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  g_child_running = 0;
  if (r < 0) return false;
  if (WIFSIGNALED(status)) {
    if (WTERMSIG(status) == SIGINT)
      std::cout << "\ninterrupted\n";
    else
      std::cerr << "pgolog: error: the command ended with signal " << WTERMSIG(status) << "\n";
    std::cout.flush();
    return false;
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

// ---------------------------------------------------------------------------
// Commands, for both weight types (double, or Rational under :exact).

template <class W>
struct Ops {
  static belief::Belief<W>& cur(Session& s) {
    if constexpr (std::is_same_v<W, double>)
      return s.st_.bd;
    else
      return s.st_.br;
  }
  static belief::Updater<W>& upd(Session& s) {
    if constexpr (std::is_same_v<W, double>)
      return *s.st_.model->ud;
    else
      return *s.st_.model->ur;
  }
  static std::string weight_text(const W& w, bool exact) {
    std::string t = support::fmt_num(support::to_double(w));
    if (exact) {
      std::string ex = support::exact_text(w);
      if (ex != t) t += " (" + ex + ")";
    }
    return t;
  }
  static std::string configs(size_t n) { return fmt::format("{} configuration{}", n, n == 1 ? "" : "s"); }

  // Lowers a checked argument; false (diagnostics printed) on errors.
  static bool lower(Session& s, const SynTerm& syn, support::Diagnostics& diags, T& out) {
    out = domain::lower(syn, diags);
    if (diags.has_errors()) {
      s.print_diags(diags);
      return false;
    }
    s.print_diags(diags);  // warnings
    return true;
  }

  static void event_out(Session& s, const char* source, T g, size_t n, const std::string& text) {
    if (s.json_) {
      json j;
      j["t"] = time_json(s.st_.now);
      j["source"] = source;
      j["action"] = ast::show(g);
      j["configurations"] = n;
      s.add_watches(j);
      std::cout << j.dump() << "\n";
    } else {
      std::cout << text << "\n";
      s.print_watch_lines();
    }
  }

  static bool command(Session& s, const SynTerm& c, Cmd k) {
    switch (k) {
      case Cmd::Bel: return bel(s, c.args[0]);
      case Cmd::Do: return do_action(s, c.args[0]);
      case Cmd::Observe: return observe(s, c.args[0]);
      case Cmd::Time: return time(s, c.args[0]);
      case Cmd::Belief: return belief_table(s);
      case Cmd::Project: return project(s, c.args[0], c.args.size() > 1 ? &c.args[1] : nullptr);
      case Cmd::Run: return run(s, c.args[0]);
      case Cmd::Solve: return solve(s, c);
      case Cmd::Decl: break;
    }
    return false;
  }

  static bool bel(Session& s, const SynTerm& arg) {
    const domain::Domain& d = *s.st_.model->d;
    support::Diagnostics diags;
    check::check_expression(d, arg, diags);
    T f;
    if (!lower(s, arg, diags, f)) return false;
    if (!check::is_formula(d, f)) {
      bool unknown = (f->is_atom() || f->is_compound()) && f->op == Op::User && !d.fluent(f->name, f->arity);
      s.error(arg.loc, "bel(F) needs a formula, but '" + ast::show(f) + "' is " +
                           (unknown ? "not a declared fluent" : "a value, not a formula"));
      return false;
    }
    W v = upd(s).bel(cur(s), f);
    if (s.json_) {
      json j;
      j["bel"] = ast::show(f);
      j["value"] = json_number(support::to_double(v));
      if (s.exact_) j["exact"] = support::exact_text(v);
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "bel(" << ast::show(f) << ") = " << weight_text(v, s.exact_) << "\n";
    }
    return true;
  }

  static bool do_action(Session& s, const SynTerm& arg) {
    const domain::Domain& d = *s.st_.model->d;
    semantics::Engine& e = *s.st_.model->e;
    support::Diagnostics diags;
    check::check_program_term(d, arg, false, diags);
    T a;
    if (!lower(s, arg, diags, a)) return false;
    if (!e.is_action(a)) {
      bool prog = (a->is_atom() || a->is_compound()) && a->op == Op::User && d.proc(a->name, a->arity);
      s.error(arg.loc, "do(A) needs a primitive action, but '" + ast::show(a) + "' is " +
                           (prog ? "a procedure: use run(P) or project(P) for programs" : "not an action"));
      return false;
    }
    if (a->op == Op::Reply) {
      s.error(arg.loc, "'" + ast::show(a) + "' is an exogenous action: use observe(" + ast::show(a) + ")");
      return false;
    }
    if (a->op == Op::TUpdate) {
      s.error(arg.loc, "the clock is advanced with time(T), not do(tUpdate(T))");
      return false;
    }
    auto& u = upd(s);
    belief::Belief<W> adv = u.advance(cur(s), s.st_.now);
    T g = e.ground_action(a, adv->entries[0].s);
    size_t bad = 0;
    for (auto& en : adv->entries)
      if (!e.poss(g, en.s)) ++bad;
    if (bad > 0) {
      s.error(arg.loc, fmt::format("'{}' is not possible now: its precondition is false in {} of {} at t={}",
                                   ast::show(g), bad, configs(adv->entries.size()), s.st_.now.to_string()));
      return false;
    }
    belief::Belief<W> nb = u.act(cur(s), g, s.st_.now);
    cur(s) = nb;
    s.st_.history.push_back(Event{false, g, s.st_.now});
    event_out(s, "controller", g, nb->entries.size(),
              fmt::format("did {} at t={} ({})", ast::show(g), s.st_.now.to_string(), configs(nb->entries.size())));
    return true;
  }

  static bool observe(Session& s, const SynTerm& arg) {
    const domain::Domain& d = *s.st_.model->d;
    semantics::Engine& e = *s.st_.model->e;
    support::Diagnostics diags;
    check::check_program_term(d, arg, false, diags);
    T x;
    if (!lower(s, arg, diags, x)) return false;
    if (x->op != Op::Reply) {
      s.error(arg.loc, "observe(X) needs a sensor reply reply(Id, V), got '" + ast::show(x) + "'");
      return false;
    }
    auto& u = upd(s);
    belief::Belief<W> adv = u.advance(cur(s), s.st_.now);
    T g = e.ground_action(x, adv->entries[0].s);
    auto nb = u.observe(cur(s), g, s.st_.now);
    if (!nb) {
      s.error(arg.loc, fmt::format("the observation '{}' has probability 0 at t={}: no configuration of the belief "
                                   "is about to execute it (the belief is unchanged)",
                                   ast::show(g), s.st_.now.to_string()));
      return false;
    }
    cur(s) = *nb;
    s.st_.history.push_back(Event{true, g, s.st_.now});
    event_out(s, "world", g, (*nb)->entries.size(),
              fmt::format("observed {} at t={} ({})", ast::show(g), s.st_.now.to_string(),
                          configs((*nb)->entries.size())));
    return true;
  }

  static bool time(Session& s, const SynTerm& arg) {
    const domain::Domain& d = *s.st_.model->d;
    semantics::Engine& e = *s.st_.model->e;
    support::Diagnostics diags;
    check::check_expression(d, arg, diags);
    T te;
    if (!lower(s, arg, diags, te)) return false;
    T v = e.value(te, cur(s)->entries[0].s);
    if (!v->is_num()) {
      s.error(arg.loc, "time(T) needs a number, got '" + ast::show(v) + "'");
      return false;
    }
    Num t = v->num;
    if (!std::isfinite(t.to_double())) {
      s.error(arg.loc, "time(T) needs a finite number, got " + t.to_string());
      return false;
    }
    if (t < s.st_.now) {
      s.error(arg.loc, "time cannot go back: it is t=" + s.st_.now.to_string() + ", and time(" + t.to_string() +
                           ") is earlier");
      return false;
    }
    T g = ast::compound(ast::names().tupdate, {ast::number(t)});
    belief::Belief<W> nb = upd(s).act(cur(s), g, t);
    cur(s) = nb;
    s.st_.now = t;
    s.st_.history.push_back(Event{false, g, t});
    event_out(s, "clock", g, nb->entries.size(),
              fmt::format("time is now {} ({})", t.to_string(), configs(nb->entries.size())));
    return true;
  }

  static bool belief_table(Session& s) {
    const domain::Domain& d = *s.st_.model->d;
    belief::Belief<W> b = cur(s);
    std::vector<const belief::Entry<W>*> es;
    for (auto& en : b->entries) es.push_back(&en);
    std::stable_sort(es.begin(), es.end(), [](auto* x, auto* y) { return y->w < x->w; });
    // Register keys set anywhere.
    std::vector<T> regs;
    for (auto* en : es)
      for (auto& [k, v] : en->s->kv)
        if (k->op == Op::Reg && std::find(regs.begin(), regs.end(), k) == regs.end()) regs.push_back(k);
    // name -> value per entry
    std::map<std::string, std::vector<T>> vals;
    for (size_t i = 0; i < es.size(); ++i) {
      for (auto& [name, v] : online::visible_fluents(d, es[i]->s)) vals[name].push_back(v);
      for (T r : regs) vals[ast::show(r)].push_back(semantics::value_of(d, es[i]->s, r));
    }
    std::vector<std::string> differ, same;
    for (auto& [name, vs] : vals) {
      bool all = std::all_of(vs.begin(), vs.end(), [&](T v) { return v == vs[0]; });
      (all ? same : differ).push_back(name);
    }
    if (s.json_) {
      json j;
      j["t"] = time_json(s.st_.now);
      json arr = json::array();
      for (size_t i = 0; i < es.size(); ++i) {
        json x;
        x["weight"] = json_number(support::to_double(es[i]->w));
        if (s.exact_) x["exact"] = support::exact_text(es[i]->w);
        json f = json::object();
        for (auto& [name, vs] : vals) f[name] = value_json(vs[i]);
        x["fluents"] = f;
        x["ll"] = ast::show(es[i]->ll);
        arr.push_back(x);
      }
      j["configurations"] = arr;
      std::cout << j.dump() << "\n";
      return true;
    }
    std::cout << fmt::format("belief at t={}: {}\n", s.st_.now.to_string(), configs(es.size()));
    T kernel = ast::atom(ast::names().kernel);
    const domain::ProcDecl* kp = d.proc(ast::names().kernel, 0);
    T kernel_body = kp ? kp->body : nullptr;
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> head{"weight"};
    for (auto& n : differ) head.push_back(n);
    head.push_back("process model");
    rows.push_back(head);
    // Process models: kernelProc folded unless that makes two different
    // models read the same; cut, but never two different ones to one text.
    std::vector<std::string> models;
    std::map<std::string, std::set<T>> by_text;
    for (auto* en : es) by_text[ast::show(fold_kernel(en->ll, kernel_body, kernel))].insert(en->ll);
    for (auto* en : es) {
      std::string folded = ast::show(fold_kernel(en->ll, kernel_body, kernel));
      models.push_back(by_text[folded].size() > 1 ? ast::show(en->ll) : folded);
    }
    models = distinct_cuts(models);
    for (size_t i = 0; i < es.size(); ++i) {
      std::vector<std::string> r{weight_text(es[i]->w, s.exact_)};
      for (auto& n : differ) r.push_back(ast::show(vals[n][i]));
      r.push_back(models[i]);
      rows.push_back(r);
    }
    std::vector<size_t> width(head.size(), 0);
    for (auto& r : rows)
      for (size_t c = 0; c + 1 < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
    for (auto& r : rows) {
      std::string line = " ";
      for (size_t c = 0; c < r.size(); ++c) {
        line += " ";
        line += c + 1 < r.size() ? fmt::format("{:<{}}", r[c], width[c]) : r[c];
        if (c + 1 < r.size()) line += " ";
      }
      std::cout << line << "\n";
    }
    if (!same.empty()) {
      std::string line = es.size() == 1 ? "fluents:" : "same in all:";
      for (auto& n : same) line += " " + n + "=" + ast::show(vals[n][0]);
      std::cout << line << "\n";
    }
    return true;
  }

  // project(P) and project(P, Options) (see repl_project_options.hpp).
  static bool project(Session& s, const SynTerm& arg, const SynTerm* opts) {
    const domain::Domain& d = *s.st_.model->d;
    support::Diagnostics diags;
    T p = domain::lower(arg, diags);
    std::unordered_set<const domain::ProcDecl*> seen;
    bool closed = !diags.has_errors() && uses_bel(d, p, seen);
    check::check_program_term(d, arg, closed, diags);
    if (!lower(s, arg, diags, p)) return false;
    ProjectOptions po;
    po.queries = domain_queries(d);
    if (opts) {
      if (!read_project_options(d, *s.st_.model->e, cur(s)->entries[0].s, s.st_.now, *opts, po, diags)) {
        s.print_diags(diags);
        return false;
      }
      s.print_diags(diags);  // warnings
    }
    const std::vector<projection::QuerySpec>& qs = po.queries;
    // A query about beliefs needs the controller's belief at the end of each
    // run: a closed-loop projection (P itself need not be a GOLOG_rp program).
    for (auto& q : qs) {
      std::unordered_set<const domain::ProcDecl*> qseen;
      if (uses_bel(d, q.expr, qseen)) closed = true;
    }
    return guarded(s.interactive_, [&]() -> bool {
      try {
        projection::Report r = projection::project_from_belief<W>(*s.st_.model->e, upd(s), cur(s), p, closed,
                                                                  po.lim, qs, s.exact_);
        r.program = ast::show(p);
        if (s.json_) {
          print_json(r, s.exact_, false);
          return true;
        }
        std::ostringstream cap;
        std::streambuf* old = std::cout.rdbuf(cap.rdbuf());
        print_text(r, "", 0, s.exact_, false);
        std::cout.rdbuf(old);
        std::string out = cap.str();
        size_t nl = out.find('\n');
        std::cout << fmt::format("projection of '{}' from the belief at t={} ({}{})\n", r.program,
                                 s.st_.now.to_string(), configs(cur(s)->entries.size()),
                                 closed ? ", closed loop" : "")
                  << (nl == std::string::npos ? "" : out.substr(nl + 1));
        std::cout.flush();
        return true;
      } catch (const semantics::RuntimeError& err) {
        s.error(err.loc, err.message);
        return false;
      }
    });
  }

  // solve(P, H, U) from the current belief: the policy's value and the first choice points.
  static bool solve(Session& s, const SynTerm& c) {
    support::Diagnostics diags;
    check::check_program_term(*s.st_.model->d, c, true, diags);
    T p;
    if (!lower(s, c, diags, p)) return false;
    return guarded(s.interactive_, [&]() -> bool {
      try {
        std::vector<projection::Start> starts;
        for (auto& en : cur(s)->entries)
          starts.push_back({support::to_num(en.w), {ast::compound(ast::names().withpol, {en.ll, p}), en.s, cur(s), 0}});
        auto pol = projection::build_policy<W>(*s.st_.model->e, upd(s), starts, projection::Limits{}, {}, s.exact_);
        print_solve_summary(pol, s.st_.now, s.exact_, s.json_);
        return true;
      } catch (const semantics::RuntimeError& err) {
        s.error(err.loc, err.message);
        return false;
      }
    });
  }

  static bool run(Session& s, const SynTerm& arg) {
    const domain::Domain& d = *s.st_.model->d;
    support::Diagnostics diags;
    check::check_program_term(d, arg, true, diags);
    T p;
    if (!lower(s, arg, diags, p)) return false;
    return guarded(s.interactive_, [&]() -> bool {
      try {
        belief::Belief<W> b = cur(s);
        std::mt19937_64 g(projection::mix_seed(s.seed_, 1));
        size_t pick = online::draw_entry(b, g);
        const auto& truth = b->entries[pick];
        online::RunOptions ro;
        ro.seed = s.seed_;
        for (auto& w : s.st_.watches) ro.watch.push_back({w.text, w.f});  // as pgolog run --watch
        RunPrinter pr(d, s.json_, !ro.watch.empty());
        if (s.json_) {
          pr.start(ast::show(p), "<repl>", "sim", s.seed_, truth.s);
        } else {
          std::ostringstream os;
          RunPrinter tmp(d, false, false, os);
          tmp.start(ast::show(p), "", "sim", s.seed_, truth.s);
          std::string out = os.str();
          size_t nl = out.find('\n');
          std::cout << fmt::format("run of '{}' from the belief at t={} (world sim, seed {})\n", ast::show(p),
                                   s.st_.now.to_string(), s.seed_)
                    << (nl == std::string::npos ? "" : out.substr(nl + 1));
        }
        auto res = online::run_sim<W>(*s.st_.model->e, upd(s), b, truth.s, truth.ll, p, ro,
                                      [&](const online::Event& ev) { pr.event(ev); });
        std::cout.flush();
        if (res.status == "error") {
          s.error(res.loc, res.message);
          return false;
        }
        return true;
      } catch (const semantics::RuntimeError& err) {
        std::cout.flush();
        s.error(err.loc, err.message);
        return false;
      }
    });
  }
};

// ---------------------------------------------------------------------------

void Session::print_diags(support::Diagnostics& ds) {
  if (ds.all().empty()) return;
  std::cout.flush();
  ds.sort();
  std::cerr << support::render_all(ds, colour_);
  std::cerr.flush();
}

void Session::error(support::Loc loc, const std::string& msg) {
  support::Diagnostics ds;
  ds.error(loc, msg);
  print_diags(ds);
}

void Session::message(const std::string& msg) {
  if (json_)
    std::cout << json({{"message", msg}}).dump() << "\n";
  else
    std::cout << msg << "\n";
}

bool Session::read_file_source(const std::string& path, Source& out, support::Loc at) {
  std::error_code ec;
  if (path == "-") {
    error(at, "the REPL reads its input from standard input; '-' cannot be loaded");
    return false;
  }
  if (std::filesystem::is_directory(path, ec)) {
    error(at, "cannot read '" + path + "': is a directory");
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error(at, "cannot read '" + path + "': " + (std::filesystem::exists(path, ec) ? "permission denied" : "no such file"));
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  out = Source{support::sources().add(path, path, ss.str()), path, false, {}};
  return true;
}

std::shared_ptr<Model> Session::build(const std::vector<Source>& srcs, size_t first_new,
                                      std::vector<std::string>& redefined) {
  auto m = std::make_shared<Model>();
  m->d = std::make_unique<domain::Domain>();
  support::Diagnostics diags;
  domain::load_stdlib(*m->d, diags);
  domain::LoadOptions opt;
  opt.allow_redefine = true;
  std::set<uint32_t> new_ids;
  for (size_t i = 0; i < srcs.size(); ++i) {
    const Source& src = srcs[i];
    auto cl = syntax::parse_file(src.id, diags);
    if (src.typed) {
      std::vector<SynTerm> keep;
      for (size_t k : src.pick)
        if (k < cl.size()) keep.push_back(std::move(cl[k]));
      cl = std::move(keep);
    }
    std::string dir = src.typed ? "" : std::filesystem::path(src.path).parent_path().string();
    domain::load_clauses(*m->d, std::move(cl), dir, diags, opt, i >= first_new ? &redefined : nullptr);
    if (i >= first_new) new_ids.insert(src.id);
  }
  domain::finish(*m->d);
  check::CheckOptions co;
  co.require_main = false;
  co.rp = check::CheckOptions::Rp::Off;  // the REPL's programs are checked when given (project, run)
  check::check_domain(*m->d, diags, co);
  support::Diagnostics shown;
  bool errors = diags.has_errors();
  for (auto& dg : diags.all())
    if ((errors && dg.severity != support::Severity::Warning) || first_new == 0 || new_ids.count(dg.loc.file))
      shown.add(dg.severity, dg.loc, dg.message);
  if (errors && first_new > 0 && first_new < srcs.size()) {
    bool in_new = false;
    for (auto& dg : diags.all())
      if (dg.severity == support::Severity::Error && new_ids.count(dg.loc.file)) in_new = true;
    if (!in_new) {
      // The new clauses are fine by themselves but break what was loaded before.
      const support::SourceFile& f = support::sources().get(srcs[first_new].id);
      size_t off = f.text.find_first_not_of(" \t\r\n");
      support::Diagnostics lead;
      lead.error(f.loc_of(off == std::string::npos ? 0 : off),
                 "with this input the domain has errors (below); it is left unchanged");
      print_diags(lead);
    }
  }
  print_diags(shown);
  if (errors) return nullptr;
  m->e = std::make_unique<semantics::Engine>(*m->d);
  try {
    m->init = projection::initial_situations(*m->e);
  } catch (const semantics::RuntimeError& err) {
    error(err.loc, err.message);
    return nullptr;
  }
  m->ud = std::make_unique<belief::Updater<double>>(*m->e);
  m->ur = std::make_unique<belief::Updater<Rational>>(*m->e);
  m->b0d = m->ud->initial(m->init);
  m->b0r = m->ur->initial(m->init);
  return m;
}

void Session::reset_belief() {
  st_.history.clear();
  st_.now = Num(0);
  st_.bd = st_.model->b0d;
  st_.br = st_.model->b0r;
}

bool Session::apply_domain_change(std::vector<Source> srcs, size_t first_new, const std::vector<std::string>& what) {
  std::vector<std::string> redefined;
  auto m = build(srcs, first_new, redefined);
  if (!m) return false;
  // Whether the new files change the model: by their clauses.
  std::string why;
  for (size_t i = first_new; i < srcs.size() && why.empty(); ++i) {
    support::Diagnostics ignored;
    auto cl = syntax::parse_file(srcs[i].id, ignored);
    std::vector<const SynTerm*> ptrs;
    for (auto& c : cl) ptrs.push_back(&c);
    why = model_change(*st_.model->d, *m->d, ptrs);
  }
  st_.sources = std::move(srcs);
  for (auto& w : what) message(w);
  for (auto& r : redefined) message("redefined " + r);
  install_model(m, why);
  return true;
}



bool Session::start(const std::vector<std::string>& files) {
  std::vector<Source> srcs;
  for (auto& f : files) {
    Source src;
    if (!read_file_source(f, src, {})) return false;
    srcs.push_back(src);
  }
  std::vector<std::string> redefined;
  auto m = build(srcs, 0, redefined);
  if (!m) return false;
  st_.sources = std::move(srcs);
  st_.model = m;
  reset_belief();
  return true;
}

std::string Session::banner() const {
  std::string files;
  for (auto& s : st_.sources)
    if (!s.typed) files += (files.empty() ? "" : ", ") + s.path;
  size_t n = st_.model->init.size();
  return fmt::format("pgolog {} repl{}: {} initial situation{}. :help for help, Ctrl-D to leave.",
                     PGOLOG_VERSION, files.empty() ? "" : " on " + files, n, n == 1 ? "" : "s");
}

std::vector<std::string> Session::completion_names() const {
  std::set<std::string> out;
  const domain::Domain& d = *st_.model->d;
  for (auto& [k, p] : d.procs) {
    const std::string& n = ast::sym_name(p.name);
    if (!n.empty() && n[0] != '$') out.insert(n);
  }
  for (auto& [k, f] : d.fluents) out.insert(ast::sym_name(f.name));
  for (auto& [k, a] : d.actions) out.insert(ast::sym_name(a.name));
  for (const char* b : {"send", "reply", "tUpdate", "tossHead", "tossTail", "set", "clip", "assign", "start", "reg",
                        // commands
                        "bel", "btest", "do", "observe", "time", "belief", "project", "run", "solve",
                        // program and formula constructs
                        "nil", "if", "while", "prob", "withPol", "conc", "let", "foreach", "print", "neg", "some",
                        "all", "true", "false"})
    out.insert(b);
  for (auto& p : d.processes)
    if (p.name->is_atom()) out.insert(ast::sym_name(p.name->name));
  return {out.begin(), out.end()};
}

void Session::print_help() {
  static const char* text =
      "inputs (end with '.'; several lines until the clause ends):\n"
      "  bel(F).                  the current belief in formula F\n"
      "  do(A).                   execute controller action A (e.g. send(fork, inspect))\n"
      "  observe(reply(Id, V)).   an observed sensor reply\n"
      "  time(T).                 advance the clock to T (tUpdate(T))\n"
      "  belief.                  the belief state: weight, differing fluents, process model\n"
      "  project(P).              project program P from the current belief\n"
      "  project(P, [horizon(T), max_steps(N), query(F), explain]).  ... with options\n"
      "  run(P).                  run P online against a simulated world drawn from the belief\n"
      "  solve(P, H, U).          the policy's value and the option values at P's first choice point\n"
      "  proc(...). fluent(...).  any declaration adds to the domain; one that changes the\n"
      "                           model (not a procedure of the plan, a query) resets the belief\n"
      "meta commands:\n"
      "  :load FILE               load another file\n"
      "  :reload                  re-read the loaded files (drops clauses typed in)\n"
      "  :reset                   back to the initial belief at t=0\n"
      "  :undo                    take back the last do, observe or time\n"
      "  :watch F                 print bel(F) after every command that changes the belief\n"
      "  :watch                   list the watched formulas\n"
      "  :unwatch F, :unwatch     stop watching F, or every formula\n"
      "  :exact                   toggle exact rational arithmetic\n"
      "  :seed N                  random seed of run(P) (default 0)\n"
      "  :format json|text        output format\n"
      "  :help                    this text\n"
      "  :quit                    leave (also Ctrl-D)\n";
  if (json_)
    std::cout << json({{"help", text}}).dump() << "\n";
  else
    std::cout << text;
}

bool Session::replay(bool exact) {
  Model& m = *st_.model;
  if (exact) {
    belief::Belief<Rational> b = m.b0r;
    for (auto& ev : st_.history) {
      if (ev.observe) {
        auto r = m.ur->observe(b, ev.g, ev.t);
        if (!r) return false;
        b = *r;
      } else {
        b = m.ur->act(b, ev.g, ev.t);
      }
    }
    st_.br = b;
  } else {
    belief::Belief<double> b = m.b0d;
    for (auto& ev : st_.history) {
      if (ev.observe) {
        auto r = m.ud->observe(b, ev.g, ev.t);
        if (!r) return false;
        b = *r;
      } else {
        b = m.ud->act(b, ev.g, ev.t);
      }
    }
    st_.bd = b;
  }
  return true;
}

bool Session::meta(const std::string& line, uint32_t id) {
  const support::SourceFile& sf = support::sources().get(id);
  size_t off = sf.text.find(':');
  size_t end = line.find_first_of(" \t");
  std::string cmd = line.substr(0, end);
  std::string arg = end == std::string::npos ? "" : trim(line.substr(end));
  support::Loc cmd_loc = sf.loc_of(off, cmd.size());
  support::Loc arg_loc = arg.empty() ? cmd_loc : sf.loc_of(sf.text.find(arg, off + cmd.size()), arg.size());
  auto no_arg = [&]() {
    if (arg.empty()) return true;
    error(arg_loc, "'" + cmd + "' takes no argument");
    return false;
  };
  if (cmd == ":help" || cmd == ":h" || cmd == ":?") {
    print_help();
    return true;
  }
  if (cmd == ":quit" || cmd == ":q") {
    if (!no_arg()) return false;
    quit_ = true;
    return true;
  }
  if (cmd == ":exact") {
    bool want = !exact_;
    if (arg == "on") want = true;
    else if (arg == "off") want = false;
    else if (!arg.empty()) {
      error(arg_loc, "':exact' takes 'on', 'off' or nothing (toggle)");
      return false;
    }
    support::set_exact_arithmetic(want);
    if (want != exact_ && !replay(want)) {
      error(cmd_loc, "cannot replay the belief's history in the other arithmetic");
      return false;
    }
    exact_ = want;
    message(exact_ ? "exact arithmetic on: weights are fractions" : "exact arithmetic off: weights are doubles");
    return true;
  }
  if (cmd == ":seed") {
    uint64_t v = 0;
    bool ok = !arg.empty() && arg.size() <= 19 && arg.find_first_not_of("0123456789") == std::string::npos;
    if (ok) v = std::stoull(arg);
    if (!ok) {
      error(arg_loc, "':seed' needs a non-negative integer, e.g. ':seed 42'");
      return false;
    }
    seed_ = v;
    message("seed " + std::to_string(seed_));
    return true;
  }
  if (cmd == ":format") {
    if (arg != "json" && arg != "text") {
      error(arg_loc, "':format' takes 'json' or 'text'");
      return false;
    }
    json_ = arg == "json";
    message("format " + arg);
    return true;
  }
  if (cmd == ":reset") {
    if (!no_arg()) return false;
    reset_belief();
    message("belief reset to the initial belief (t=0)");
    print_watches();
    return true;
  }
  if (cmd == ":undo" || cmd == ":u") return no_arg() && undo(cmd_loc);
  if (cmd == ":watch" || cmd == ":w") return watch(arg, arg_loc, id);
  if (cmd == ":unwatch") return unwatch(arg, arg_loc, id);
  if (cmd == ":load" || cmd == ":l") {
    std::string path = arg;
    if (path.size() >= 2 && (path[0] == '\'' || path[0] == '"') && path.back() == path[0])
      path = path.substr(1, path.size() - 2);
    if (path.empty()) {
      error(cmd_loc, "':load' needs a file name, e.g. ':load programs/shipreject.pg'");
      return false;
    }
    Source src;
    if (!read_file_source(path, src, arg_loc)) return false;
    std::vector<Source> srcs = st_.sources;
    srcs.push_back(src);
    return apply_domain_change(srcs, srcs.size() - 1, {"loaded " + path});
  }
  if (cmd == ":reload" || cmd == ":r") {
    if (!no_arg()) return false;
    std::vector<Source> srcs;
    size_t dropped = 0;
    std::string names;
    for (auto& s : st_.sources) {
      if (s.typed) {
        dropped += s.pick.size();
        continue;
      }
      Source src;
      if (!read_file_source(s.path, src, cmd_loc)) return false;
      srcs.push_back(src);
      names += (names.empty() ? "" : ", ") + s.path;
    }
    std::vector<std::string> what{names.empty() ? "reloaded (no files)" : "reloaded " + names};
    if (dropped) what.push_back(fmt::format("dropped {} clause{} typed in", dropped, dropped == 1 ? "" : "s"));
    bool was_moved = !st_.history.empty() || st_.now != Num(0);
    st_.history.clear();  // the reset is reported below, once
    st_.now = Num(0);
    if (!apply_domain_change(srcs, 0, what)) return false;
    if (was_moved) message("belief reset to the initial belief (t=0)");
    return true;
  }
  error(cmd_loc, "unknown meta command '" + cmd + "' (:help lists them)");
  return false;
}

bool Session::clauses(uint32_t id) {
  support::Diagnostics diags;
  auto cl = syntax::parse_file(id, diags);
  if (diags.has_errors()) {
    print_diags(diags);
    return false;
  }
  print_diags(diags);
  std::vector<size_t> pending;
  std::vector<std::string> what;
  auto flush = [&]() -> bool {
    if (pending.empty()) return true;
    std::vector<Source> srcs = st_.sources;
    srcs.push_back(Source{id, "", true, pending});
    // domain/2 replaces silently in the loader: say "redefined" ourselves.
    for (auto& w : what)
      if (w.rfind("D domain '", 0) == 0) {
        std::string name = w.substr(10, w.size() - 11);
        if (st_.model->d->domains.count(ast::sym(name))) w = "R" + w.substr(1);
      }
    bool ok;
    {
      // "R ..." entries: always redefined.
      std::vector<std::string> plain;
      for (auto& w : what) plain.push_back(w[0] == 'R' ? "D " + w.substr(2) : w);
      std::vector<std::string> redefined_domains;
      for (auto& w : what)
        if (w[0] == 'R') redefined_domains.push_back(w.substr(2));
      std::vector<std::string> redefined;
      auto m = build(srcs, srcs.size() - 1, redefined);
      ok = m != nullptr;
      if (ok) {
        std::vector<const SynTerm*> added;
        for (size_t k : pending) added.push_back(&cl[k]);
        std::string why = model_change(*st_.model->d, *m->d, added);
        st_.sources = srcs;
        for (auto& w : plain) {
          bool defines = w[0] == 'D';
          std::string desc = w.substr(2);
          bool re = std::find(redefined.begin(), redefined.end(), desc) != redefined.end() ||
                    std::find(redefined_domains.begin(), redefined_domains.end(), desc) != redefined_domains.end();
          message((defines ? (re ? "redefined " : "defined ") : "added ") + desc);
        }
        install_model(m, why);
      }
    }
    pending.clear();
    what.clear();
    return ok;
  };
  for (size_t i = 0; i < cl.size(); ++i) {
    const SynTerm& c = cl[i];
    Cmd k = classify(c);
    if (k == Cmd::Decl) {
      if (!known_declaration(c)) {
        std::string sig = c.kind == SynKind::Compound || c.kind == SynKind::Atom ? "'" + head_sig(c) + "'" : "this";
        error(c.loc, "unknown input " + sig +
                         ": expected a command (bel(F), do(A), observe(reply(Id, V)), time(T), belief, project(P), "
                         "run(P)), a declaration (proc, fluent, action, ...) or a meta command (:help)");
        return false;
      }
      bool defines;
      std::string desc = describe(c, defines);
      what.push_back(std::string(defines ? "D " : "A ") + desc);
      pending.push_back(i);
      continue;
    }
    if (!flush() || !(exact_ ? Ops<Rational>::command(*this, c, k) : Ops<double>::command(*this, c, k))) {
      if (i > 0) {
        support::Diagnostics n;
        n.note(cl[0].loc, "the whole input is undone, the clauses before the error too");
        print_diags(n);
      }
      return false;
    }
  }
  if (!flush()) {
    if (cl.size() > 1) {
      support::Diagnostics n;
      n.note(cl[0].loc, "the whole input is undone, the clauses before the error too");
      print_diags(n);
    }
    return false;
  }
  return true;
}

bool Session::handle(const std::string& text) {
  ++input_no_;
  uint32_t id = support::sources().add("<input " + std::to_string(input_no_) + ">", "", text);
  if (size_t bad = support::invalid_utf8_at(text); bad != std::string::npos) {
    error(support::sources().get(id).loc_of(bad), text[bad] == '\0' ? "input is not text (contains a NUL byte)"
                                                                       : "not valid UTF-8 (" + support::describe_byte(text, bad) + ")");
    return false;
  }
  SessionState saved = st_;
  bool saved_exact = exact_;
  bool ok = false;
  std::string t = trim(text);
  support::set_exact_arithmetic(exact_);
  try {
    ok = (!t.empty() && t[0] == ':') ? meta(t, id) : clauses(id);
  } catch (const semantics::RuntimeError& e) {
    support::Loc loc = e.loc;
    if (!loc.known()) loc = support::sources().get(id).loc_of(text.find_first_not_of(" \t\r\n"), t.size());
    error(loc, e.message);
    ok = false;
  }
  std::cout.flush();
  if (!ok) {
    st_ = saved;
    exact_ = saved_exact;
  }
  support::set_exact_arithmetic(exact_);
  return ok;
}

}  // namespace pg::cli::repl
