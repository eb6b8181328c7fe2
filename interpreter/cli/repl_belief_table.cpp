#include "cli/repl_belief_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "ast/printer.hpp"
#include "cli/json_number.hpp"
#include "cli/repl_display.hpp"
#include "cli/repl_output.hpp"
#include "online/run.hpp"

namespace pg::cli::repl {

using ast::Op;
using ast::T;
using json = nlohmann::ordered_json;

namespace {

json value_json(T t) {
  if (t->is_num()) return json_number(t->num);
  if (t->op == Op::True) return true;
  if (t->op == Op::False) return false;
  if (t->op == Op::Nil) return nullptr;
  if (t->is_atom()) return ast::sym_name(t->name);
  return ast::show(t);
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

// Process models: kernelProc folded unless that makes two different models
// read the same; cut, but never two different ones to one text.
template <class W>
std::vector<std::string> model_texts(const domain::Domain& d, const std::vector<const belief::Entry<W>*>& es) {
  T kernel = ast::atom(ast::names().kernel);
  const domain::ProcDecl* kp = d.proc(ast::names().kernel, 0);
  T kernel_body = kp ? kp->body : nullptr;
  std::vector<std::string> models;
  std::map<std::string, std::set<T>> by_text;
  for (auto* en : es) by_text[ast::show(fold_kernel(en->ll, kernel_body, kernel))].insert(en->ll);
  for (auto* en : es) {
    std::string folded = ast::show(fold_kernel(en->ll, kernel_body, kernel));
    models.push_back(by_text[folded].size() > 1 ? ast::show(en->ll) : folded);
  }
  return distinct_cuts(models);
}

}  // namespace

template <class W>
void print_belief_table(const domain::Domain& d, belief::Belief<W> b, const support::Num& now, bool exact, bool json_out) {
  std::vector<const belief::Entry<W>*> es;
  for (auto& en : b->entries) es.push_back(&en);
  std::stable_sort(es.begin(), es.end(), [](auto* x, auto* y) { return y->w < x->w; });
  // Register keys set anywhere.
  std::vector<T> regs;
  for (auto* en : es)
    for (auto& [k, v] : en->s->kv())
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
  if (json_out) {
    json j;
    j["t"] = json_number(now);
    json arr = json::array();
    for (size_t i = 0; i < es.size(); ++i) {
      json x;
      x["weight"] = json_number(support::to_double(es[i]->w));
      if (exact) x["exact"] = support::exact_text(es[i]->w);
      json f = json::object();
      for (auto& [name, vs] : vals) f[name] = value_json(vs[i]);
      x["fluents"] = f;
      x["ll"] = ast::show(es[i]->ll);
      arr.push_back(x);
    }
    j["configurations"] = arr;
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << fmt::format("belief at t={}: {}\n", now.to_string(), configurations(es.size()));
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> head{"weight"};
  for (auto& n : differ) head.push_back(n);
  head.push_back("process model");
  rows.push_back(head);
  std::vector<std::string> models = model_texts(d, es);
  for (size_t i = 0; i < es.size(); ++i) {
    std::vector<std::string> r{weight_text(es[i]->w, exact)};
    for (auto& n : differ) r.push_back(ast::show(vals[n][i]));
    r.push_back(models[i]);
    rows.push_back(r);
  }
  for (auto& line : table_lines(rows)) std::cout << line << "\n";
  if (!same.empty()) {
    std::string line = es.size() == 1 ? "fluents:" : "same in all:";
    for (auto& n : same) line += " " + n + "=" + ast::show(vals[n][0]);
    std::cout << line << "\n";
  }
}

template void print_belief_table<double>(const domain::Domain&, belief::Belief<double>, const support::Num&, bool, bool);
template void print_belief_table<support::Rational>(const domain::Domain&, belief::Belief<support::Rational>,
                                                    const support::Num&, bool, bool);

}  // namespace pg::cli::repl
