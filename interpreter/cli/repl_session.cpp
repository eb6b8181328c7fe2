#include "cli/repl_session.hpp"

#include <fmt/format.h>

#include <iostream>
#include <set>

#include "ast/printer.hpp"
#include "cli/repl_clauses.hpp"
#include "cli/repl_commands.hpp"
#include "grammar/parser.hpp"
#include "support/utf8.hpp"

#ifndef PGOLOG_VERSION
#define PGOLOG_VERSION "dev"
#endif

namespace pg::cli::repl {

using support::Num;
using syntax::SynKind;
using syntax::SynTerm;

size_t belief_size(const Context& cx) { return cx.exact ? cx.st.br->entries.size() : cx.st.bd->entries.size(); }

void reset_belief(Context& cx) {
  cx.st.history.clear();
  cx.st.now = Num(0);
  cx.st.bd = cx.st.model->b0d;
  cx.st.br = cx.st.model->b0r;
}

bool replay(Context& cx, bool exact) {
  Model& m = *cx.st.model;
  if (exact) {
    auto b = replay_events(*m.ur, m.b0r, cx.st.history);
    if (!b) return false;
    cx.st.br = *b;
  } else {
    auto b = replay_events(*m.ud, m.b0d, cx.st.history);
    if (!b) return false;
    cx.st.bd = *b;
  }
  return true;
}

void install_model(Context& cx, std::shared_ptr<Model> m, const std::string& why) {
  bool moved = !cx.st.history.empty() || cx.st.now != Num(0);
  cx.st.model = m;
  cx.st.bd = m->b0d;
  cx.st.br = m->b0r;
  bool kept = why.empty() && replay(cx, cx.exact);
  if (!kept) reset_belief(cx);
  recheck_watches(cx);
  if (!moved) return;
  if (kept) {
    cx.out.message(fmt::format("belief kept at t={} ({}): the model is unchanged", cx.st.now.to_string(),
                               configurations(belief_size(cx))));
  } else {
    cx.out.message("belief reset to the initial belief (t=0): " + (why.empty() ? "the history does not replay" : why));
    print_watches(cx);
  }
}

Session::Session(bool colour, bool interactive) {
  cx_.out.colour = colour;
  cx_.interactive = interactive;
}

bool Session::start(const std::vector<std::string>& files, const std::map<std::string, syntax::SynTerm>& params) {
  cx_.params = params;
  std::vector<Source> srcs;
  for (auto& f : files) {
    Source src;
    if (!read_file_source(cx_.out, f, src, {})) return false;
    srcs.push_back(src);
  }
  std::vector<std::string> redefined;
  auto m = build_model(cx_.out, srcs, 0, redefined, cx_.params);
  if (!m) return false;
  cx_.st.sources = std::move(srcs);
  cx_.st.model = m;
  reset_belief(cx_);
  return true;
}

std::string Session::banner() const {
  std::string files;
  for (auto& s : cx_.st.sources)
    if (!s.typed) files += (files.empty() ? "" : ", ") + s.path;
  size_t n = cx_.st.model->init.size();
  return fmt::format("pgolog {} repl{}: {} initial situation{}. :help for help, Ctrl-D to leave.",
                     PGOLOG_VERSION, files.empty() ? "" : " on " + files, n, n == 1 ? "" : "s");
}

std::vector<std::string> Session::completion_names() const {
  std::set<std::string> out;
  const domain::Domain& d = *cx_.st.model->d;
  for (auto& [k, p] : d.procs) {
    const std::string& n = ast::sym_name(p.name);
    if (!n.empty() && n[0] != '$') out.insert(n);
  }
  for (auto& [k, f] : d.fluents()) out.insert(ast::sym_name(f.name));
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

bool Session::clauses(uint32_t id) {
  support::Diagnostics diags;
  auto cl = syntax::parse_file(id, diags);
  if (diags.has_errors()) {
    cx_.out.diags(diags);
    return false;
  }
  cx_.out.diags(diags);
  // Declarations wait in `pending` and are added together before the next
  // command (and at the end of the input).
  std::vector<size_t> pending;
  auto flush = [&]() -> bool {
    if (pending.empty()) return true;
    bool ok = add_declarations(cx_, id, cl, pending);
    pending.clear();
    return ok;
  };
  for (size_t i = 0; i < cl.size(); ++i) {
    const SynTerm& c = cl[i];
    std::optional<Cmd> k = clause_command(c);
    if (!k) {
      if (!clause_kind(c)) {
        std::string sig = c.kind == SynKind::Compound || c.kind == SynKind::Atom ? "'" + head_sig(c) + "'" : "this";
        cx_.out.error(c.loc, "unknown input " + sig +
                                 ": expected a command (bel(F), do(A), observe(reply(Id, V)), time(T), belief, "
                                 "project(P), run(P)), a declaration (proc, fluent, action, ...) or a meta command "
                                 "(:help)");
        return false;
      }
      if (std::string why = not_typable(*clause_kind(c)); !why.empty()) {
        cx_.out.error(c.loc, why);
        return false;
      }
      pending.push_back(i);
      continue;
    }
    Invocation inv;
    inv.cmd = *k;
    inv.clause = &c;
    inv.input = id;
    if (!flush() || !dispatch(cx_, inv)) {
      if (i > 0) cx_.out.input_undone(cl[0].loc);
      return false;
    }
  }
  if (!flush()) {
    if (cl.size() > 1) cx_.out.input_undone(cl[0].loc);
    return false;
  }
  return true;
}

bool Session::handle(const std::string& text) {
  ++input_no_;
  uint32_t id = support::sources().add("<input " + std::to_string(input_no_) + ">", "", text);
  if (size_t bad = support::invalid_utf8_at(text); bad != std::string::npos) {
    cx_.out.error(support::sources().get(id).loc_of(bad), text[bad] == '\0'
                                                              ? "input is not text (contains a NUL byte)"
                                                              : "not valid UTF-8 (" + support::describe_byte(text, bad) + ")");
    return false;
  }
  SessionState saved = cx_.st;
  bool saved_exact = cx_.exact;
  bool ok = false;
  std::string t = trim(text);
  support::set_exact_arithmetic(cx_.exact);
  try {
    ok = (!t.empty() && t[0] == ':') ? meta(cx_, t, id) : clauses(id);
  } catch (const semantics::RuntimeError& e) {
    support::Loc loc = e.loc;
    if (!loc.known()) loc = support::sources().get(id).loc_of(text.find_first_not_of(" \t\r\n"), t.size());
    cx_.out.error(loc, e.message);
    ok = false;
  }
  std::cout.flush();
  if (!ok) {
    cx_.st = saved;
    cx_.exact = saved_exact;
  }
  support::set_exact_arithmetic(cx_.exact);
  return ok;
}

}  // namespace pg::cli::repl
