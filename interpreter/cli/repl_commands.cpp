#include "cli/repl_commands.hpp"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <unordered_set>

#include "ast/printer.hpp"
#include "check/checker.hpp"
#include "cli/json_number.hpp"
#include "cli/policy_output.hpp"
#include "cli/repl_belief_table.hpp"
#include "cli/repl_fork_guard.hpp"
#include "cli/repl_project_options.hpp"
#include "cli/report_output.hpp"
#include "cli/run_output.hpp"
#include "online/run.hpp"
#include "projection/closed_loop.hpp"
#include "projection/policy.hpp"
#include "projection/sampling.hpp"

namespace pg::cli::repl {

using ast::Op;
using ast::T;
using support::Num;
using support::Rational;
using syntax::SynKind;
using syntax::SynTerm;
using json = nlohmann::ordered_json;

namespace {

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

// Runs a long command f under the fork guard; a runtime error of the engine
// in it (a command that evaluates a formula itself) is reported. The drivers'
// errors are values (Report::error, Policy::error) the commands print.
bool guarded_command(Context& cx, const std::function<bool()>& f) {
  return guarded(cx.interactive, [&]() -> bool {
    try {
      return f();
    } catch (const semantics::RuntimeError& err) {
      cx.out.error(err.loc, err.message);
      return false;
    }
  });
}

// The clause commands, in weight type W (double, or Rational under :exact).
template <class W>
struct Ops {
  // Lowers a checked argument; false (diagnostics printed) on errors.
  static bool lower(Context& cx, const SynTerm& syn, support::Diagnostics& diags, T& out) {
    out = domain::lower(syn, diags);
    if (diags.has_errors()) {
      cx.out.diags(diags);
      return false;
    }
    cx.out.diags(diags);  // warnings
    return true;
  }
  // Checks and lowers a program (an action) argument; `closed`: it may use bel/btest.
  static bool program(Context& cx, const SynTerm& syn, bool closed, T& out) {
    support::Diagnostics diags;
    check::check_program_term(*cx.st.model->d, syn, closed, diags);
    return lower(cx, syn, diags, out);
  }
  // Checks and lowers an expression (a formula, a time) argument.
  static bool expression(Context& cx, const SynTerm& syn, T& out) {
    support::Diagnostics diags;
    check::check_expression(*cx.st.model->d, syn, diags);
    return lower(cx, syn, diags, out);
  }

  // Makes nb, reached by event ev, the current belief and prints the event
  // (`source`: who made it; `text`: the line in text form).
  static void record(Context& cx, belief::Belief<W> nb, const Event& ev, const char* source, const std::string& text) {
    current<W>(cx) = nb;
    cx.st.history.push(ev);
    if (cx.out.json) {
      json j;
      j["t"] = json_number(cx.st.now);
      j["source"] = source;
      j["action"] = ast::show(ev.g);
      j["configurations"] = nb->entries.size();
      add_watches(cx, j);
      std::cout << j.dump() << "\n";
    } else {
      std::cout << text << "\n";
      print_watch_lines(cx);
    }
  }

  // Action a ground in the belief advanced to now (`adv`: that belief).
  static T ground_now(Context& cx, T a, belief::Belief<W>& adv) {
    adv = updater<W>(cx).advance(current<W>(cx), cx.st.now);
    return cx.st.model->e->ground_action(a, adv->entries[0].s);
  }

  static bool bel(Context& cx, const SynTerm& arg) {
    const domain::Domain& d = *cx.st.model->d;
    T f;
    if (!expression(cx, arg, f)) return false;
    if (!require_formula(cx.out, d, f, arg.loc, "bel(F)")) return false;
    W v = updater<W>(cx).bel(current<W>(cx), f);
    if (cx.out.json) {
      json j;
      j["bel"] = ast::show(f);
      j["value"] = json_number(support::to_double(v));
      if (cx.exact) j["exact"] = support::exact_text(v);
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "bel(" << ast::show(f) << ") = " << weight_text(v, cx.exact) << "\n";
    }
    return true;
  }

  static bool do_action(Context& cx, const SynTerm& arg) {
    const domain::Domain& d = *cx.st.model->d;
    semantics::Engine& e = *cx.st.model->e;
    T a;
    if (!program(cx, arg, false, a)) return false;
    if (!e.is_action(a)) {
      bool prog = (a->is_atom() || a->is_compound()) && a->op == Op::User && d.proc(a->name, a->arity);
      cx.out.error(arg.loc, "do(A) needs a primitive action, but '" + ast::show(a) + "' is " +
                           (prog ? "a procedure: use run(P) or project(P) for programs" : "not an action"));
      return false;
    }
    if (a->op == Op::Reply) {
      cx.out.error(arg.loc, "'" + ast::show(a) + "' is an exogenous action: use observe(" + ast::show(a) + ")");
      return false;
    }
    if (a->op == Op::TUpdate) {
      cx.out.error(arg.loc, "the clock is advanced with time(T), not do(tUpdate(T))");
      return false;
    }
    belief::Belief<W> adv;
    T g = ground_now(cx, a, adv);
    size_t bad = 0;
    for (auto& en : adv->entries)
      if (!e.poss(g, en.s)) ++bad;
    if (bad > 0) {
      cx.out.error(arg.loc, fmt::format("'{}' is not possible now: its precondition is false in {} of {} at t={}",
                                   ast::show(g), bad, configurations(adv->entries.size()), cx.st.now.to_string()));
      return false;
    }
    belief::Belief<W> nb = updater<W>(cx).act(current<W>(cx), g, cx.st.now);
    record(cx, nb, Event{false, g, cx.st.now}, "controller",
           fmt::format("did {} at t={} ({})", ast::show(g), cx.st.now.to_string(), configurations(nb->entries.size())));
    return true;
  }

  static bool observe(Context& cx, const SynTerm& arg) {
    T x;
    if (!program(cx, arg, false, x)) return false;
    if (x->op != Op::Reply) {
      cx.out.error(arg.loc, "observe(X) needs a sensor reply reply(Id, V), got '" + ast::show(x) + "'");
      return false;
    }
    belief::Belief<W> adv;
    T g = ground_now(cx, x, adv);
    auto nb = updater<W>(cx).observe(current<W>(cx), g, cx.st.now);
    if (!nb) {
      cx.out.error(arg.loc, fmt::format("the observation '{}' has probability 0 at t={}: no configuration of the belief "
                                   "is about to execute it (the belief is unchanged)",
                                   ast::show(g), cx.st.now.to_string()));
      return false;
    }
    record(cx, *nb, Event{true, g, cx.st.now}, "world",
           fmt::format("observed {} at t={} ({})", ast::show(g), cx.st.now.to_string(),
                       configurations((*nb)->entries.size())));
    return true;
  }

  static bool time(Context& cx, const SynTerm& arg) {
    semantics::Engine& e = *cx.st.model->e;
    T te;
    if (!expression(cx, arg, te)) return false;
    T v = e.value(te, current<W>(cx)->entries[0].s);
    if (!v->is_num()) {
      cx.out.error(arg.loc, "time(T) needs a number, got '" + ast::show(v) + "'");
      return false;
    }
    Num t = v->num;
    if (!std::isfinite(t.to_double())) {
      cx.out.error(arg.loc, "time(T) needs a finite number, got " + t.to_string());
      return false;
    }
    if (t < cx.st.now) {
      cx.out.error(arg.loc, "time cannot go back: it is t=" + cx.st.now.to_string() + ", and time(" + t.to_string() +
                           ") is earlier");
      return false;
    }
    T g = ast::compound(ast::names().tupdate, {ast::number(t)});
    belief::Belief<W> nb = updater<W>(cx).act(current<W>(cx), g, t);
    cx.st.now = t;
    record(cx, nb, Event{false, g, t}, "clock",
           fmt::format("time is now {} ({})", t.to_string(), configurations(nb->entries.size())));
    return true;
  }

  // project(P) and project(P, Options) (see repl_project_options.hpp).
  static bool project(Context& cx, const SynTerm& arg, const SynTerm* opts) {
    const domain::Domain& d = *cx.st.model->d;
    support::Diagnostics diags;
    T p = domain::lower(arg, diags);
    std::unordered_set<const domain::ProcDecl*> seen;
    bool closed = !diags.has_errors() && uses_bel(d, p, seen);
    check::check_program_term(d, arg, closed, diags);
    if (!lower(cx, arg, diags, p)) return false;
    ProjectOptions po;
    po.queries = domain_queries(d);
    if (opts) {
      if (!read_project_options(d, *cx.st.model->e, current<W>(cx)->entries[0].s, cx.st.now, *opts, po, diags)) {
        cx.out.diags(diags);
        return false;
      }
      cx.out.diags(diags);  // warnings
    }
    const std::vector<projection::QuerySpec>& qs = po.queries;
    // A query about beliefs needs the controller's belief at the end of each
    // run: a closed-loop projection (P itself need not be a GOLOG_rp program).
    for (auto& q : qs) {
      std::unordered_set<const domain::ProcDecl*> qseen;
      if (uses_bel(d, q.expr, qseen)) closed = true;
    }
    return guarded_command(cx, [&]() -> bool {
      projection::Report r = projection::project_from_belief<W>(*cx.st.model->e, updater<W>(cx), current<W>(cx), p, closed,
                                                                po.lim, qs, cx.exact);
      if (r.error) {
        cx.out.error(r.error->loc, r.error->message);
        return false;
      }
      r.program = ast::show(p);
      if (cx.out.json) {
        print_json(r, cx.exact, false);
        return true;
      }
      std::ostringstream cap;
      std::streambuf* old = std::cout.rdbuf(cap.rdbuf());
      print_text(r, "", 0, cx.exact, false);
      std::cout.rdbuf(old);
      std::string out = cap.str();
      size_t nl = out.find('\n');
      std::cout << fmt::format("projection of '{}' from the belief at t={} ({}{})\n", r.program,
                               cx.st.now.to_string(), configurations(current<W>(cx)->entries.size()),
                               closed ? ", closed loop" : "")
                << (nl == std::string::npos ? "" : out.substr(nl + 1));
      std::cout.flush();
      return true;
    });
  }

  // solve(P, H, U) from the current belief: the policy's value and the first choice points.
  static bool solve(Context& cx, const SynTerm& c) {
    T p;
    if (!program(cx, c, true, p)) return false;
    return guarded_command(cx, [&]() -> bool {
      std::vector<projection::Start> starts;
      for (auto& en : current<W>(cx)->entries)
        starts.push_back({support::to_num(en.w), {ast::compound(ast::names().withpol, {en.ll, p}), en.s, current<W>(cx), 0}});
      auto pol = projection::build_policy<W>(*cx.st.model->e, updater<W>(cx), starts, projection::Limits{}, {}, cx.exact);
      if (pol.error) {
        cx.out.error(pol.error->loc, pol.error->message);
        return false;
      }
      print_solve_summary(pol, cx.st.now, cx.exact, cx.out.json);
      return true;
    });
  }

  static bool run(Context& cx, const SynTerm& arg) {
    const domain::Domain& d = *cx.st.model->d;
    T p;
    if (!program(cx, arg, true, p)) return false;
    return guarded_command(cx, [&]() -> bool {
      belief::Belief<W> b = current<W>(cx);
      std::mt19937_64 g(projection::mix_seed(cx.seed, 1));
      size_t pick = online::draw_entry(b, g);
      const auto& truth = b->entries[pick];
      online::RunOptions ro;
      ro.seed = cx.seed;
      for (auto& w : cx.st.watches) ro.watch.push_back({w.text, w.f});  // as pgolog run --watch
      RunPrinter pr(d, cx.out.json, !ro.watch.empty());
      if (cx.out.json) {
        pr.start(ast::show(p), "<repl>", "sim", cx.seed, truth.s);
      } else {
        std::ostringstream os;
        RunPrinter tmp(d, false, false, os);
        tmp.start(ast::show(p), "", "sim", cx.seed, truth.s);
        std::string out = os.str();
        size_t nl = out.find('\n');
        std::cout << fmt::format("run of '{}' from the belief at t={} (world sim, seed {})\n", ast::show(p),
                                 cx.st.now.to_string(), cx.seed)
                  << (nl == std::string::npos ? "" : out.substr(nl + 1));
      }
      auto res = online::run_sim<W>(*cx.st.model->e, updater<W>(cx), b, truth.s, truth.ll, p, ro,
                                    [&](const online::Event& ev) {
                                      online::Event own = ev;
                                      own.message = in_repl_words(std::move(own.message));
                                      pr.event(own);
                                    });
      std::cout.flush();
      if (res.status == "error") {
        cx.out.error(res.loc, res.message);
        return false;
      }
      return true;
    });
  }
};


// ---------------------------------------------------------------------------
// The meta commands.

// The meta command takes no argument; else reports that it does not.
bool no_arg(Context& cx, const Invocation& inv) {
  if (inv.arg.empty()) return true;
  cx.out.error(inv.arg_loc, "'" + inv.name + "' takes no argument");
  return false;
}

bool help(Context& cx) {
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
  if (cx.out.json)
    std::cout << json({{"help", text}}).dump() << "\n";
  else
    std::cout << text;
  return true;
}

bool quit(Context& cx, const Invocation& inv) {
  if (!no_arg(cx, inv)) return false;
  cx.quit = true;
  return true;
}

bool exact(Context& cx, const Invocation& inv) {
  bool want = !cx.exact;
  if (inv.arg == "on")
    want = true;
  else if (inv.arg == "off")
    want = false;
  else if (!inv.arg.empty()) {
    cx.out.error(inv.arg_loc, "':exact' takes 'on', 'off' or nothing (toggle)");
    return false;
  }
  support::set_exact_arithmetic(want);
  if (want != cx.exact && !replay(cx, want)) {
    cx.out.error(inv.name_loc, "cannot replay the belief's history in the other arithmetic");
    return false;
  }
  cx.exact = want;
  cx.out.message(cx.exact ? "exact arithmetic on: weights are fractions" : "exact arithmetic off: weights are doubles");
  return true;
}

bool seed(Context& cx, const Invocation& inv) {
  const std::string& arg = inv.arg;
  if (arg.empty() || arg.size() > 19 || arg.find_first_not_of("0123456789") != std::string::npos) {
    cx.out.error(inv.arg_loc, "':seed' needs a non-negative integer, e.g. ':seed 42'");
    return false;
  }
  cx.seed = std::stoull(arg);
  cx.out.message("seed " + std::to_string(cx.seed));
  return true;
}

bool format(Context& cx, const Invocation& inv) {
  if (inv.arg != "json" && inv.arg != "text") {
    cx.out.error(inv.arg_loc, "':format' takes 'json' or 'text'");
    return false;
  }
  cx.out.json = inv.arg == "json";
  cx.out.message("format " + inv.arg);
  return true;
}

bool reset(Context& cx, const Invocation& inv) {
  if (!no_arg(cx, inv)) return false;
  reset_belief(cx);
  cx.out.message("belief reset to the initial belief (t=0)");
  print_watches(cx);
  return true;
}

bool undo(Context& cx, const Invocation& inv) {
  if (!no_arg(cx, inv)) return false;
  if (cx.st.history.empty()) {
    cx.out.error(inv.name_loc, "nothing to undo: no do, observe or time since the belief was last reset");
    return false;
  }
  Event ev = cx.st.history.pop();
  if (!replay(cx, cx.exact)) {
    cx.out.error(inv.name_loc, "cannot replay the belief's history without its last event");
    return false;
  }
  cx.st.now = cx.st.history.time();
  std::string what = command_text(ev);
  size_t n = belief_size(cx);
  if (cx.out.json) {
    json j;
    j["undone"] = what;
    j["t"] = json_number(cx.st.now);
    j["configurations"] = n;
    add_watches(cx, j);
    std::cout << j.dump() << "\n";
    return true;
  }
  std::cout << fmt::format("undid {}: back at t={} ({})\n", what, cx.st.now.to_string(), configurations(n));
  print_watch_lines(cx);
  return true;
}

bool load(Context& cx, const Invocation& inv) {
  std::string path = inv.arg;
  if (path.size() >= 2 && (path[0] == '\'' || path[0] == '"') && path.back() == path[0])
    path = path.substr(1, path.size() - 2);
  if (path.empty()) {
    cx.out.error(inv.name_loc, "':load' needs a file name, e.g. ':load programs/shipreject.pg'");
    return false;
  }
  Source src;
  if (!read_file_source(cx.out, path, src, inv.arg_loc)) return false;
  std::vector<Source> srcs = cx.st.sources;
  srcs.push_back(src);
  return apply_domain_change(cx, srcs, srcs.size() - 1, {"loaded " + path});
}

bool reload(Context& cx, const Invocation& inv) {
  if (!no_arg(cx, inv)) return false;
  std::vector<Source> srcs;
  size_t dropped = 0;
  std::string names;
  for (auto& s : cx.st.sources) {
    if (s.typed) {
      dropped += s.pick.size();
      continue;
    }
    Source src;
    if (!read_file_source(cx.out, s.path, src, inv.name_loc)) return false;
    srcs.push_back(src);
    names += (names.empty() ? "" : ", ") + s.path;
  }
  std::vector<std::string> what{names.empty() ? "reloaded (no files)" : "reloaded " + names};
  if (dropped) what.push_back(fmt::format("dropped {} clause{} typed in", dropped, dropped == 1 ? "" : "s"));
  bool was_moved = !cx.st.history.empty() || cx.st.now != Num(0);
  cx.st.history.clear();  // the reset is reported below, once
  cx.st.now = Num(0);
  if (!apply_domain_change(cx, srcs, 0, what)) return false;
  if (was_moved) cx.out.message("belief reset to the initial belief (t=0)");
  return true;
}

// The meta commands' names, short forms first.
struct MetaName {
  const char* name;
  Cmd cmd;
};
constexpr MetaName kMeta[] = {{":help", Cmd::Help},   {":h", Cmd::Help},       {":?", Cmd::Help},
                              {":quit", Cmd::Quit},   {":q", Cmd::Quit},       {":exact", Cmd::Exact},
                              {":seed", Cmd::Seed},   {":format", Cmd::Format}, {":reset", Cmd::Reset},
                              {":undo", Cmd::Undo},   {":u", Cmd::Undo},       {":watch", Cmd::Watch},
                              {":w", Cmd::Watch},     {":unwatch", Cmd::Unwatch}, {":load", Cmd::Load},
                              {":l", Cmd::Load},      {":reload", Cmd::Reload}, {":r", Cmd::Reload}};

}  // namespace

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::optional<Cmd> clause_command(const SynTerm& c) {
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
  return std::nullopt;
}

std::optional<Cmd> meta_command(const std::string& name) {
  for (const MetaName& m : kMeta)
    if (name == m.name) return m.cmd;
  return std::nullopt;
}

bool dispatch(Context& cx, const Invocation& inv) {
  // The clause commands in the session's arithmetic.
  auto weighted = [&](auto f) { return cx.exact ? f(Ops<Rational>{}) : f(Ops<double>{}); };
  const SynTerm* c = inv.clause;
  switch (inv.cmd) {
    case Cmd::Bel: return weighted([&](auto ops) { return ops.bel(cx, c->args[0]); });
    case Cmd::Do: return weighted([&](auto ops) { return ops.do_action(cx, c->args[0]); });
    case Cmd::Observe: return weighted([&](auto ops) { return ops.observe(cx, c->args[0]); });
    case Cmd::Time: return weighted([&](auto ops) { return ops.time(cx, c->args[0]); });
    case Cmd::Belief:
      if (cx.exact)
        print_belief_table<Rational>(*cx.st.model->d, cx.st.br, cx.st.now, true, cx.out.json);
      else
        print_belief_table<double>(*cx.st.model->d, cx.st.bd, cx.st.now, false, cx.out.json);
      return true;
    case Cmd::Project:
      return weighted([&](auto ops) { return ops.project(cx, c->args[0], c->args.size() > 1 ? &c->args[1] : nullptr); });
    case Cmd::Run: return weighted([&](auto ops) { return ops.run(cx, c->args[0]); });
    case Cmd::Solve: return weighted([&](auto ops) { return ops.solve(cx, *c); });
    case Cmd::Help: return help(cx);
    case Cmd::Quit: return quit(cx, inv);
    case Cmd::Exact: return exact(cx, inv);
    case Cmd::Seed: return seed(cx, inv);
    case Cmd::Format: return format(cx, inv);
    case Cmd::Reset: return reset(cx, inv);
    case Cmd::Undo: return undo(cx, inv);
    case Cmd::Watch: return watch(cx, inv.arg, inv.input);
    case Cmd::Unwatch: return unwatch(cx, inv.arg, inv.arg_loc, inv.input);
    case Cmd::Load: return load(cx, inv);
    case Cmd::Reload: return reload(cx, inv);
  }
  return false;
}

bool meta(Context& cx, const std::string& line, uint32_t id) {
  const support::SourceFile& sf = support::sources().get(id);
  size_t off = sf.text.find(':');
  size_t end = line.find_first_of(" \t");
  Invocation inv;
  inv.name = line.substr(0, end);
  inv.arg = end == std::string::npos ? "" : trim(line.substr(end));
  inv.name_loc = sf.loc_of(off, inv.name.size());
  inv.arg_loc = inv.arg.empty() ? inv.name_loc : sf.loc_of(sf.text.find(inv.arg, off + inv.name.size()), inv.arg.size());
  inv.input = id;
  std::optional<Cmd> k = meta_command(inv.name);
  if (!k) {
    cx.out.error(inv.name_loc, "unknown meta command '" + inv.name + "' (:help lists them)");
    return false;
  }
  inv.cmd = *k;
  return dispatch(cx, inv);
}

}  // namespace pg::cli::repl
