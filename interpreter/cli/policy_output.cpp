#include "cli/policy_output.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "cli/json_number.hpp"
#include "support/format.hpp"

namespace pg::cli {

using projection::Policy;

namespace {

std::string num_text(double v, const std::string& ex, bool exact) {
  std::string s = support::fmt_num(v);
  if (exact && !ex.empty() && ex != s) s += " (" + ex + ")";
  return s;
}

std::string loc_text(const support::Loc& l) {
  if (!l.known()) return "";
  return fmt::format(" at {}:{}:{}", support::sources().get(l.file).name, l.line, l.col);
}

nlohmann::ordered_json time_json(const support::Num& t) { return json_number(t); }

std::string dot_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

void print_policy_node(const Policy& p, size_t i, bool exact, bool with_next, std::ostream& out) {
  const auto& n = p.nodes[i];
  std::string bel;
  for (size_t k = 0; k < n.bel.size(); ++k)
    bel += fmt::format("  bel({})={}", n.bel[k].first, num_text(n.bel[k].second, n.bel_exact[k], exact));
  out << fmt::format("node {}  t={}  p={}{}\n", i + 1, n.time.to_string(), num_text(n.p, n.p_exact, exact), bel);
  out << fmt::format("  {}{}\n", n.choice_point, loc_text(n.loc));
  size_t w = 6;
  for (auto& o : n.options) w = std::max(w, o.label.size());
  for (size_t k = 0; k < n.options.size(); ++k) {
    const auto& o = n.options[k];
    out << fmt::format("    {:<{}}  {}{}\n", o.label, w, num_text(o.value, o.exact, exact), k == n.best ? "   <- taken" : "");
  }
  if (with_next && !n.next.empty()) {
    std::string next;
    for (auto& e : n.next) next += fmt::format("  node {} (p={})", e.node + 1, num_text(e.p, e.exact, exact));
    out << "  next" << next << "\n";
  }
}

void print_policy_text(const Policy& p, const std::string& program, const std::string& file, bool exact) {
  std::cout << fmt::format("policy of '{}' in {}: value {}\n", program, file,
                           num_text(p.value.value_or(0), p.value_exact, exact));
  std::cout << fmt::format("{} choice point{}", p.nodes.size(), p.nodes.size() == 1 ? "" : "s");
  if (!p.roots.empty()) {
    std::cout << "; first:";
    for (auto& e : p.roots) std::cout << fmt::format("  node {} (p={})", e.node + 1, num_text(e.p, e.exact, exact));
  }
  std::cout << "\n";
  for (size_t i = 0; i < p.nodes.size(); ++i) print_policy_node(p, i, exact, true, std::cout);
}

void print_policy_json(const Policy& p, const std::string& program, bool exact) {
  nlohmann::ordered_json j;
  j["program"] = program;
  j["value"] = json_number(p.value.value_or(0));
  if (exact) j["exact"] = p.value_exact;
  auto edges = [&](const std::vector<projection::PolicyEdge>& es) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (auto& e : es) {
      nlohmann::ordered_json x;
      x["node"] = e.node + 1;
      x["p"] = json_number(e.p);
      if (exact) x["exact"] = e.exact;
      a.push_back(x);
    }
    return a;
  };
  j["roots"] = edges(p.roots);
  nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
  for (size_t i = 0; i < p.nodes.size(); ++i) {
    const auto& n = p.nodes[i];
    nlohmann::ordered_json x;
    x["id"] = i + 1;
    x["t"] = time_json(n.time);
    x["p"] = json_number(n.p);
    if (exact) x["p_exact"] = n.p_exact;
    nlohmann::ordered_json b = nlohmann::ordered_json::object();
    for (size_t k = 0; k < n.bel.size(); ++k) b[n.bel[k].first] = json_number(n.bel[k].second);
    x["bel"] = b;
    if (exact) {
      nlohmann::ordered_json be = nlohmann::ordered_json::object();
      for (size_t k = 0; k < n.bel.size(); ++k) be[n.bel[k].first] = n.bel_exact[k];
      x["bel_exact"] = be;
    }
    x["choice_point"] = n.choice_point;
    nlohmann::ordered_json opts = nlohmann::ordered_json::array();
    for (auto& o : n.options) {
      nlohmann::ordered_json y;
      y["option"] = o.label;
      y["value"] = json_number(o.value);
      if (exact) y["exact"] = o.exact;
      opts.push_back(y);
    }
    x["options"] = opts;
    x["choice"] = n.options[n.best].label;
    x["next"] = edges(n.next);
    nodes.push_back(x);
  }
  j["nodes"] = nodes;
  nlohmann::ordered_json st;
  st["decision_nodes"] = p.stats.decision_nodes;
  st["memo_hits"] = p.stats.memo_hits;
  st["seconds"] = p.stats.seconds;
  j["stats"] = st;
  std::cout << j.dump() << "\n";
}

void print_solve_summary(const Policy& p, const support::Num& now, bool exact, bool json) {
  if (json) {
    print_policy_json(p, "solve", exact);
    return;
  }
  if (!p.value) {
    std::cout << "solve from the belief at t=" << now.to_string() << ": the program begins no solve\n";
    return;
  }
  std::cout << fmt::format("solve from the belief at t={}: policy value {}\n", now.to_string(),
                           num_text(*p.value, p.value_exact, exact));
  if (p.roots.empty()) std::cout << "no choice point is reached\n";
  for (auto& e : p.roots) {
    std::cout << fmt::format("first choice point (p={}):\n", num_text(e.p, e.exact, exact));
    print_policy_node(p, e.node, exact, false, std::cout);
  }
}

void print_policy_dot(const Policy& p, const std::string& program) {
  std::cout << "digraph policy {\n  node [shape=box, fontname=\"monospace\"];\n";
  std::cout << fmt::format("  start [shape=ellipse, label=\"{}\\nvalue {}\"];\n", dot_escape(program),
                           support::fmt_num(p.value.value_or(0)));
  for (size_t i = 0; i < p.nodes.size(); ++i) {
    const auto& n = p.nodes[i];
    std::string label = fmt::format("node {}  t={}  p={}", i + 1, n.time.to_string(), support::fmt_num(n.p));
    for (auto& [f, v] : n.bel) label += fmt::format("\\nbel({})={}", dot_escape(f), support::fmt_num(v));
    for (size_t k = 0; k < n.options.size(); ++k)
      label += fmt::format("\\n{}{}: {}", k == n.best ? "* " : "  ", dot_escape(n.options[k].label),
                           support::fmt_num(n.options[k].value));
    std::cout << fmt::format("  n{} [label=\"{}\"];\n", i + 1, label);
  }
  for (auto& e : p.roots) std::cout << fmt::format("  start -> n{} [label=\"{}\"];\n", e.node + 1, support::fmt_num(e.p));
  for (size_t i = 0; i < p.nodes.size(); ++i)
    for (auto& e : p.nodes[i].next)
      std::cout << fmt::format("  n{} -> n{} [label=\"{}\"];\n", i + 1, e.node + 1, support::fmt_num(e.p));
  std::cout << "}\n";
}

}  // namespace pg::cli
