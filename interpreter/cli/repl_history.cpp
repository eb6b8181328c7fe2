// The REPL's history and watches: :undo (the do/observe/time events since
// the last reset are a stack), installing a rebuilt model (keeping the belief
// by replaying the history when the model is unchanged), and :watch/:unwatch
// with the watched beliefs printed after every change of the belief.
#include <fmt/format.h>

#include <iostream>

#include "ast/printer.hpp"
#include "check/checker.hpp"
#include "cli/json_number.hpp"
#include "cli/repl_session.hpp"
#include "grammar/parser.hpp"
#include "support/format.hpp"

namespace pg::cli::repl {

using ast::Op;
using ast::T;
using support::Num;
using support::Rational;
using syntax::SynTerm;

namespace {

json time_json(const Num& t) { return json_number(t); }

}  // namespace

void Session::install_model(std::shared_ptr<Model> m, const std::string& why) {
  bool moved = !st_.history.empty() || st_.now != Num(0);
  st_.model = m;
  st_.bd = m->b0d;
  st_.br = m->b0r;
  bool kept = why.empty() && replay(exact_);
  if (!kept) reset_belief();
  recheck_watches();
  if (!moved) return;
  if (kept) {
    size_t n = exact_ ? st_.br->entries.size() : st_.bd->entries.size();
    message(fmt::format("belief kept at t={} ({} configuration{}): the model is unchanged", st_.now.to_string(), n,
                        n == 1 ? "" : "s"));
  } else {
    message("belief reset to the initial belief (t=0): " + (why.empty() ? "the history does not replay" : why));
    print_watches();
  }
}

Num Session::history_time() const {
  Num t(0);
  for (auto& ev : st_.history) t = ev.t;
  return t;
}

bool Session::undo(support::Loc at) {
  if (st_.history.empty()) {
    error(at, "nothing to undo: no do, observe or time since the belief was last reset");
    return false;
  }
  Event ev = st_.history.back();
  st_.history.pop_back();
  if (!replay(exact_)) {
    error(at, "cannot replay the belief's history without its last event");
    return false;
  }
  st_.now = history_time();
  std::string what = ev.observe ? "observe(" + ast::show(ev.g) + ")"
                     : ev.g->op == Op::TUpdate ? "time(" + ast::show(ev.g->args()[0]) + ")"
                                               : "do(" + ast::show(ev.g) + ")";
  size_t n = exact_ ? st_.br->entries.size() : st_.bd->entries.size();
  if (json_) {
    json j;
    j["undone"] = what;
    j["t"] = time_json(st_.now);
    j["configurations"] = n;
    add_watches(j);
    std::cout << j.dump() << "\n";
    return true;
  }
  std::cout << fmt::format("undid {}: back at t={} ({} configuration{})\n", what, st_.now.to_string(), n,
                           n == 1 ? "" : "s");
  print_watch_lines();
  return true;
}

T Session::meta_formula(uint32_t id, size_t off, const std::string& text) {
  // The formula is parsed in place: a copy of the input with the meta command
  // blanked out, so that columns in diagnostics are those of the input.
  const support::SourceFile& sf = support::sources().get(id);
  std::string blanked = std::string(off, ' ') + text;
  uint32_t fid = support::sources().add(sf.name, "", blanked);
  support::Diagnostics diags;
  SynTerm syn;
  if (!syntax::parse_term(fid, syn, diags)) {
    print_diags(diags);
    return nullptr;
  }
  const domain::Domain& d = *st_.model->d;
  check::check_expression(d, syn, diags);
  T f = domain::lower(syn, diags);
  if (diags.has_errors()) {
    print_diags(diags);
    return nullptr;
  }
  print_diags(diags);
  if (!check::is_formula(d, f)) {
    bool unknown = (f->is_atom() || f->is_compound()) && f->op == Op::User && !d.fluent(f->name, f->arity);
    error(syn.loc, "':watch' needs a formula, but '" + ast::show(f) + "' is " +
                       (unknown ? "not a declared fluent" : "a value, not a formula"));
    return nullptr;
  }
  return f;
}

bool Session::watch(const std::string& arg, support::Loc at, uint32_t id) {
  (void)at;
  if (arg.empty()) {
    if (st_.watches.empty()) {
      message("no watched formulas (':watch F' adds one)");
      return true;
    }
    std::string list;
    for (auto& w : st_.watches) list += (list.empty() ? "" : ", ") + std::string("bel(") + ast::show(w.f) + ")";
    message("watching " + list);
    return true;
  }
  const support::SourceFile& sf = support::sources().get(id);
  size_t off = sf.text.find(arg, sf.text.find(':'));
  T f = meta_formula(id, off, arg);
  if (!f) return false;
  for (auto& w : st_.watches)
    if (w.f == f) {
      message("already watching bel(" + ast::show(f) + ")");
      return true;
    }
  st_.watches.push_back(Watch{arg, f});
  if (json_) {
    message("watching bel(" + ast::show(f) + ")");
    print_watches();
  } else {
    message("watching bel(" + ast::show(f) + ") = " + belief_text(watch_values().back()));
  }
  return true;
}

bool Session::unwatch(const std::string& arg, support::Loc at, uint32_t id) {
  if (arg.empty()) {
    size_t n = st_.watches.size();
    st_.watches.clear();
    message(fmt::format("unwatched {} formula{}", n, n == 1 ? "" : "s"));
    return true;
  }
  const support::SourceFile& sf = support::sources().get(id);
  size_t off = sf.text.find(arg, sf.text.find(':'));
  T f = meta_formula(id, off, arg);
  if (!f) return false;
  for (size_t i = 0; i < st_.watches.size(); ++i)
    if (st_.watches[i].f == f) {
      st_.watches.erase(st_.watches.begin() + static_cast<std::ptrdiff_t>(i));
      message("unwatched bel(" + ast::show(f) + ")");
      return true;
    }
  error(at, "bel(" + ast::show(f) + ") is not watched (':watch' lists the watched formulas)");
  return false;
}

void Session::recheck_watches() {
  std::vector<Watch> keep;
  const domain::Domain& d = *st_.model->d;
  for (auto& w : st_.watches) {
    uint32_t fid = support::sources().add("<watch>", "", w.text);
    support::Diagnostics diags;
    SynTerm syn;
    bool ok = syntax::parse_term(fid, syn, diags);
    if (ok) check::check_expression(d, syn, diags);
    T f = ok && !diags.has_errors() ? domain::lower(syn, diags) : nullptr;
    if (f && !diags.has_errors() && check::is_formula(d, f)) {
      keep.push_back(Watch{w.text, f});
    } else {
      message("unwatched bel(" + ast::show(w.f) + "): not a formula of the domain any more");
    }
  }
  st_.watches = keep;
}

std::vector<std::pair<double, std::string>> Session::watch_values() {
  std::vector<std::pair<double, std::string>> out;
  for (auto& w : st_.watches) {
    if (exact_) {
      Rational v = st_.model->ur->bel(st_.br, w.f);
      out.push_back({support::to_double(v), support::exact_text(v)});
    } else {
      double v = st_.model->ud->bel(st_.bd, w.f);
      out.push_back({v, support::exact_text(v)});
    }
  }
  return out;
}

std::string Session::belief_text(const std::pair<double, std::string>& v) const {
  std::string t = support::fmt_num(v.first);
  if (exact_ && v.second != t) t += " (" + v.second + ")";
  return t;
}

void Session::add_watches(json& j) {
  if (st_.watches.empty()) return;
  auto v = watch_values();
  json b = json::object(), x = json::object();
  for (size_t i = 0; i < v.size(); ++i) {
    b[st_.watches[i].text] = json_number(v[i].first);
    x[st_.watches[i].text] = v[i].second;
  }
  j["bel"] = b;
  if (exact_) j["bel_exact"] = x;  // as pgolog run --exact has it
}

void Session::print_watch_lines() {
  auto v = watch_values();
  for (size_t i = 0; i < v.size(); ++i)
    std::cout << "  bel(" << ast::show(st_.watches[i].f) << ") = " << belief_text(v[i]) << "\n";
}

void Session::print_watches() {
  if (st_.watches.empty()) return;
  if (json_) {
    json j;
    j["t"] = time_json(st_.now);
    add_watches(j);
    std::cout << j.dump() << "\n";
  } else {
    print_watch_lines();
  }
}

}  // namespace pg::cli::repl
