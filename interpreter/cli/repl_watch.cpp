#include "cli/repl_watch.hpp"

#include <fmt/format.h>

#include <iostream>

#include "ast/printer.hpp"
#include "check/checker.hpp"
#include "cli/json_number.hpp"
#include "cli/repl_session.hpp"
#include "grammar/parser.hpp"
#include "support/format.hpp"

namespace pg::cli::repl {

using ast::T;
using support::Rational;
using syntax::SynTerm;
using json = nlohmann::ordered_json;

namespace {

// Parses and checks formula `text` typed after the meta command of input
// `id`; null (diagnostics printed) when it is not a formula.
T meta_formula(Context& cx, uint32_t id, const std::string& text) {
  // The formula is parsed in place: a copy of the input with the meta command
  // blanked out, so that columns in diagnostics are those of the input.
  const support::SourceFile& sf = support::sources().get(id);
  size_t off = sf.text.find(text, sf.text.find(':'));
  std::string blanked = std::string(off, ' ') + text;
  uint32_t fid = support::sources().add(sf.name, "", blanked);
  support::Diagnostics diags;
  SynTerm syn;
  if (!syntax::parse_term(fid, syn, diags)) {
    cx.out.diags(diags);
    return nullptr;
  }
  const domain::Domain& d = *cx.st.model->d;
  check::check_expression(d, syn, diags);
  T f = domain::lower(syn, diags);
  if (diags.has_errors()) {
    cx.out.diags(diags);
    return nullptr;
  }
  cx.out.diags(diags);
  return require_formula(cx.out, d, f, syn.loc, "':watch'") ? f : nullptr;
}

// The watched formulas' beliefs now in weight type W (value, exact text), in the order added.
template <class W>
std::vector<std::pair<double, std::string>> watch_values_in(Context& cx) {
  std::vector<std::pair<double, std::string>> out;
  for (auto& w : cx.st.watches) {
    W v = updater<W>(cx).bel(current<W>(cx), w.f);
    out.push_back({support::to_double(v), support::exact_text(v)});
  }
  return out;
}

std::vector<std::pair<double, std::string>> watch_values(Context& cx) {
  return cx.exact ? watch_values_in<Rational>(cx) : watch_values_in<double>(cx);
}

std::string belief_text(const Context& cx, const std::pair<double, std::string>& v) {
  std::string t = support::fmt_num(v.first);
  if (cx.exact && v.second != t) t += " (" + v.second + ")";
  return t;
}

}  // namespace

bool watch(Context& cx, const std::string& arg, uint32_t id) {
  if (arg.empty()) {
    if (cx.st.watches.empty()) {
      cx.out.message("no watched formulas (':watch F' adds one)");
      return true;
    }
    std::string list;
    for (auto& w : cx.st.watches) list += (list.empty() ? "" : ", ") + std::string("bel(") + ast::show(w.f) + ")";
    cx.out.message("watching " + list);
    return true;
  }
  T f = meta_formula(cx, id, arg);
  if (!f) return false;
  for (auto& w : cx.st.watches)
    if (w.f == f) {
      cx.out.message("already watching bel(" + ast::show(f) + ")");
      return true;
    }
  cx.st.watches.push_back(Watch{arg, f});
  if (cx.out.json) {
    cx.out.message("watching bel(" + ast::show(f) + ")");
    print_watches(cx);
  } else {
    cx.out.message("watching bel(" + ast::show(f) + ") = " + belief_text(cx, watch_values(cx).back()));
  }
  return true;
}

bool unwatch(Context& cx, const std::string& arg, support::Loc at, uint32_t id) {
  if (arg.empty()) {
    size_t n = cx.st.watches.size();
    cx.st.watches.clear();
    cx.out.message(fmt::format("unwatched {} formula{}", n, n == 1 ? "" : "s"));
    return true;
  }
  T f = meta_formula(cx, id, arg);
  if (!f) return false;
  for (size_t i = 0; i < cx.st.watches.size(); ++i)
    if (cx.st.watches[i].f == f) {
      cx.st.watches.erase(cx.st.watches.begin() + static_cast<std::ptrdiff_t>(i));
      cx.out.message("unwatched bel(" + ast::show(f) + ")");
      return true;
    }
  cx.out.error(at, "bel(" + ast::show(f) + ") is not watched (':watch' lists the watched formulas)");
  return false;
}

void recheck_watches(Context& cx) {
  std::vector<Watch> keep;
  const domain::Domain& d = *cx.st.model->d;
  for (auto& w : cx.st.watches) {
    uint32_t fid = support::sources().add("<watch>", "", w.text);
    support::Diagnostics diags;
    SynTerm syn;
    bool ok = syntax::parse_term(fid, syn, diags);
    if (ok) check::check_expression(d, syn, diags);
    T f = ok && !diags.has_errors() ? domain::lower(syn, diags) : nullptr;
    if (f && !diags.has_errors() && check::is_formula(d, f)) {
      keep.push_back(Watch{w.text, f});
    } else {
      cx.out.message("unwatched bel(" + ast::show(w.f) + "): not a formula of the domain any more");
    }
  }
  cx.st.watches = keep;
}

void add_watches(Context& cx, json& j) {
  if (cx.st.watches.empty()) return;
  auto v = watch_values(cx);
  json b = json::object(), x = json::object();
  for (size_t i = 0; i < v.size(); ++i) {
    b[cx.st.watches[i].text] = json_number(v[i].first);
    x[cx.st.watches[i].text] = v[i].second;
  }
  j["bel"] = b;
  if (cx.exact) j["bel_exact"] = x;  // as pgolog run --exact has it
}

void print_watch_lines(Context& cx) {
  auto v = watch_values(cx);
  for (size_t i = 0; i < v.size(); ++i)
    std::cout << "  bel(" << ast::show(cx.st.watches[i].f) << ") = " << belief_text(cx, v[i]) << "\n";
}

void print_watches(Context& cx) {
  if (cx.st.watches.empty()) return;
  if (cx.out.json) {
    json j;
    j["t"] = json_number(cx.st.now);
    add_watches(cx, j);
    std::cout << j.dump() << "\n";
  } else {
    print_watch_lines(cx);
  }
}

}  // namespace pg::cli::repl
