#include "cli/project_output.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <iostream>

#include "ast/printer.hpp"
#include "cli/explain_output.hpp"
#include "cli/json_number.hpp"
#include "cli/report_output.hpp"
#include "support/format.hpp"

namespace pg::cli {

namespace {

// A value's text as JSON: true/false, a number, or the text.
nlohmann::ordered_json text_json(const std::string& v) {
  if (v == "true") return true;
  if (v == "false") return false;
  if (!v.empty()) {
    char* end = nullptr;
    double d = std::strtod(v.c_str(), &end);
    if (end && *end == 0) {
      if (d == static_cast<double>(static_cast<int64_t>(d)) && d > -9e15 && d < 9e15) return static_cast<int64_t>(d);
      return d;
    }
  }
  return v;
}

// The exact fraction of a number written as text ("0.1" -> "1/10",
// "-2" -> "-2"); empty when the text is no number.
std::string exact_of_text(const std::string& v) {
  const bool neg = !v.empty() && v[0] == '-';
  auto n = support::Num::parse(neg ? v.substr(1) : v);
  if (!n || !n->exact()) return "";
  return (neg ? -*n : *n).fraction();
}

std::string situation_text(const TraceOut& t) {
  if (t.initial.empty()) return "no fluent set initially";
  std::string s;
  for (auto& [k, v] : t.initial) s += (s.empty() ? "" : ", ") + k + "=" + v;
  return s;
}

nlohmann::ordered_json traces_json(const ProjectResult& r, bool exact) {
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (auto& to : r.traces) {
    auto& t = to.trace;
    nlohmann::ordered_json x;
    x["probability"] = json_number(t.p);
    if (exact) x["exact"] = t.exact;
    x["status"] = t.status;
    x["initial"] = t.start_index + 1;
    nlohmann::ordered_json iv = nlohmann::ordered_json::object();
    for (auto& [k, v] : to.initial) iv[k] = text_json(v);
    x["initial_values"] = iv;
    nlohmann::ordered_json steps = nlohmann::ordered_json::array();
    for (auto& s : t.steps) {
      steps.push_back({{"t", json_number(s.time)}, {"action", ast::show(s.action)}});
    }
    x["actions"] = steps;
    arr.push_back(x);
  }
  return arr;
}

void print_traces_text(const ProjectResult& r, bool exact) {
  std::cout << (r.sampled_traces ? fmt::format("sampled runs (the first {} of seed {})\n", r.traces.size(),
                                               r.report.seed ? *r.report.seed : 0)
                                 : std::string("most probable runs\n"));
  size_t i = 0;
  for (auto& to : r.traces) {
    auto& t = to.trace;
    std::cout << fmt::format("  #{} p={}{} {} from {}\n", ++i, support::fmt_num(t.p),
                             exact ? " (" + t.exact + ")" : "", t.status, situation_text(to));
    for (auto& s : t.steps) std::cout << fmt::format("      t={:<8} {}\n", s.time.to_string(), ast::show(s.action));
  }
}

nlohmann::ordered_json case_json(const ProjectCase& c, const OutputOptions& o) {
  const ProjectResult& r = c.result;
  nlohmann::ordered_json traces = traces_json(r, o.exact);
  nlohmann::ordered_json body = report_json(r.report, o.exact, o.stats, r.traced ? &traces : nullptr);
  nlohmann::ordered_json j;
  j["program"] = body["program"];
  if (c.sweep) {
    j["sweep"] = {{"name", c.sweep->first}, {"value", text_json(c.sweep->second)}};
    if (o.exact && !exact_of_text(c.sweep->second).empty()) j["sweep"]["exact"] = exact_of_text(c.sweep->second);
  }
  if (!c.params.empty()) {
    nlohmann::ordered_json ps = nlohmann::ordered_json::object(), pe = nlohmann::ordered_json::object();
    for (auto& [k, v] : c.params) {
      ps[k] = text_json(v);
      if (o.exact && !exact_of_text(v).empty()) pe[k] = exact_of_text(v);
    }
    j["params"] = ps;
    // (with --exact every number has its fraction: the numeric parameters' here)
    if (!pe.empty()) j["params_exact"] = pe;
  }
  for (auto& [k, v] : body.items())
    if (k != "program") j[k] = v;
  return j;
}

// One cell of the table.
std::string cell(double v, const std::string& ex, const std::optional<std::pair<double, double>>& iv, bool exact) {
  std::string s = exact && !ex.empty() ? ex : support::fmt_num(v);
  if (iv) s += fmt::format(" [{},{}]", support::fmt_num(iv->first), support::fmt_num(iv->second));
  return s;
}

// The quantities of a result, as (label, cell) in a fixed order: the masses,
// then the queries (a dist query: one quantity per value, over all cases).
std::vector<std::pair<std::string, std::string>> quantities(const ProjectResult& r, bool exact,
                                                            const std::vector<std::vector<projection::DistValue>>& dv) {
  const projection::Report& rep = r.report;
  std::vector<std::pair<std::string, std::string>> out;
  out.push_back({"final", cell(rep.final, rep.final_exact, std::nullopt, exact)});
  out.push_back({"blocked", cell(rep.blocked, rep.blocked_exact, std::nullopt, exact)});
  out.push_back({"cut", cell(rep.cut, rep.cut_exact, std::nullopt, exact)});
  for (size_t i = 0; i < rep.queries.size(); ++i) {
    auto& q = rep.queries[i];
    if (!q.distribution) {
      out.push_back({q.name, q.value ? cell(*q.value, q.exact, q.interval, exact) : "none"});
      continue;
    }
    for (auto& v : dv[i]) {
      std::string c = q.undefined ? "none" : "0";
      for (auto& e : q.values)
        if (projection::dist_same(e.value, v)) c = cell(e.p, e.exact, e.interval, exact);
      out.push_back({q.name + "=" + v.text, c});
    }
  }
  return out;
}

void print_grid(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> w;
  for (auto& r : rows)
    for (size_t i = 0; i < r.size(); ++i) {
      if (w.size() <= i) w.push_back(0);
      w[i] = std::max(w[i], r[i].size());
    }
  for (auto& r : rows) {
    std::string line = " ";
    for (size_t i = 0; i < r.size(); ++i) line += (i ? "  " : " ") + (i + 1 < r.size() ? fmt::format("{:<{}}", r[i], w[i]) : r[i]);
    std::cout << line << "\n";
  }
}

void print_table_text(const std::vector<ProjectCase>& cases, const OutputOptions& o) {
  // Every value any case gives a dist query, in the canonical order.
  std::vector<std::vector<projection::DistValue>> dv;
  for (auto& c : cases) {
    auto& qs = c.result.report.queries;
    if (dv.size() < qs.size()) dv.resize(qs.size());
    for (size_t i = 0; i < qs.size(); ++i)
      for (auto& e : qs[i].values) {
        bool seen = false;
        for (auto& v : dv[i]) seen = seen || projection::dist_same(v, e.value);
        if (!seen) dv[i].push_back(e.value);
      }
  }
  for (auto& v : dv) std::sort(v.begin(), v.end(), projection::dist_less);
  std::vector<std::string> mains;
  for (auto& c : cases)
    if (std::find(mains.begin(), mains.end(), c.main) == mains.end()) mains.push_back(c.main);
  const ProjectResult& r0 = cases[0].result;
  std::string from = r0.nstarts == 0 ? std::string("the initial priors")
                                     : fmt::format("{} initial situation{}", r0.nstarts, r0.nstarts == 1 ? "" : "s");
  std::string samples = r0.report.samples ? fmt::format(" ({} samples, seed {})", *r0.report.samples, *r0.report.seed) : "";
  std::string plans;
  for (size_t i = 0; i < mains.size(); ++i) plans += (i ? ", '" : "'") + mains[i] + "'";
  std::vector<std::vector<std::string>> grid;
  if (!cases[0].sweep) {
    std::cout << fmt::format("projection of {} plans ({}) in {} from {}{}\n", mains.size(), plans, o.file, from, samples);
    std::vector<std::string> head{""};
    for (auto& c : cases) head.push_back(c.main);
    grid.push_back(head);
    std::vector<std::vector<std::pair<std::string, std::string>>> qv;
    for (auto& c : cases) qv.push_back(quantities(c.result, o.exact, dv));
    for (size_t k = 0; k < qv[0].size(); ++k) {
      std::vector<std::string> row{qv[0][k].first};
      for (auto& q : qv) row.push_back(k < q.size() ? q[k].second : "");
      grid.push_back(row);
    }
  } else {
    const std::string& name = cases[0].sweep->first;
    std::cout << fmt::format("sweep of {} in {} for {} from {}{}\n", name, o.file,
                             mains.size() == 1 ? "plan " + plans : "plans " + plans, from, samples);
    std::vector<std::string> head{name};
    auto q0 = quantities(cases[0].result, o.exact, dv);
    for (auto& m : mains)
      for (auto& [label, v] : q0) head.push_back(mains.size() == 1 ? label : m + ":" + label);
    grid.push_back(head);
    for (size_t i = 0; i < cases.size(); i += mains.size()) {
      std::vector<std::string> row{cases[i].sweep->second};
      for (size_t m = 0; m < mains.size() && i + m < cases.size(); ++m)
        for (auto& [label, v] : quantities(cases[i + m].result, o.exact, dv)) row.push_back(v);
      grid.push_back(row);
    }
  }
  print_grid(grid);
  // Explanations, traces and stats per case, after the table.
  for (auto& c : cases) {
    const ProjectResult& r = c.result;
    bool more = r.report.explain || r.traced || o.stats;
    if (!more) continue;
    std::cout << "\n" << (c.sweep ? fmt::format("{}={}, plan '{}'", c.sweep->first, c.sweep->second, c.main)
                                  : fmt::format("plan '{}'", c.main))
              << "\n";
    if (r.report.explain) std::cout << explain_text(*r.report.explain, o.exact);
    if (o.stats)
      std::cout << fmt::format("stats\n  configurations       {}\n  transitions          {}\n  seconds              {:.6f}\n",
                               r.report.stats.configurations, r.report.stats.transitions, r.report.stats.seconds);
    if (r.traced) print_traces_text(r, o.exact);
  }
}

}  // namespace

void print_cases(const std::vector<ProjectCase>& cases, const OutputOptions& o) {
  if (o.json) {
    if (!o.table) {
      std::cout << case_json(cases[0], o).dump() << "\n";
      return;
    }
    nlohmann::ordered_json arr = nlohmann::ordered_json::array();
    for (auto& c : cases) arr.push_back(case_json(c, o));
    std::cout << arr.dump() << "\n";
    return;
  }
  if (!o.table) {
    const ProjectResult& r = cases[0].result;
    print_text(r.report, o.file, r.nstarts, o.exact, o.stats);
    if (r.traced) print_traces_text(r, o.exact);
    return;
  }
  print_table_text(cases, o);
}

}  // namespace pg::cli
