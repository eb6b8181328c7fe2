#include "cli/report_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/explain_output.hpp"
#include "cli/json_number.hpp"
#include "support/format.hpp"

namespace pg::cli {

using projection::Report;

namespace {

nlohmann::ordered_json stats_json(const projection::Stats& s, bool full) {
  nlohmann::ordered_json j;
  j["configurations"] = s.configurations;
  j["transitions"] = s.transitions;
  if (full) {
    j["merges"] = s.merges;
    j["peak_configurations"] = s.peak_configurations;
    if (s.peak_config_bytes) j["bytes_per_configuration"] = s.peak_config_bytes / std::max<uint64_t>(s.peak_configurations, 1);
    j["peak_memory_kb"] = s.peak_rss_kb;
    j["terms"] = s.terms;
    j["states"] = s.states;
    j["collected"] = s.collected;
    j["collections"] = s.collections;
  }
  if (s.decision_nodes || s.memo_hits) {
    j["decision_nodes"] = s.decision_nodes;
    j["memo_hits"] = s.memo_hits;
  }
  j["seconds"] = s.seconds;
  return j;
}

}  // namespace

nlohmann::ordered_json dist_value_json(const projection::DistValue& v) {
  if (v.is_num) return json_number(v.num);
  if (v.text == "true") return true;
  if (v.text == "false") return false;
  return v.text;
}

nlohmann::ordered_json query_json(const projection::QueryResult& q, bool exact, bool sampled) {
  nlohmann::ordered_json x;
  x["name"] = q.name;
  x["formula"] = q.formula;
  x["kind"] = q.distribution ? "distribution" : q.probability ? "probability" : "expectation";
  if (q.distribution) {
    if (q.undefined) {
      x["values"] = nullptr;
      return x;
    }
    nlohmann::ordered_json vs = nlohmann::ordered_json::array();
    for (auto& e : q.values) {
      nlohmann::ordered_json v;
      v["value"] = dist_value_json(e.value);
      if (exact && e.value.is_num && !e.value.num.is_integer() && e.value.num.exact())
        v["value_exact"] = e.value.num.fraction();
      v["p"] = json_number(e.p);
      if (exact) v["exact"] = e.exact;
      if (e.interval) v["interval"] = {json_number(e.interval->first), json_number(e.interval->second)};
      vs.push_back(v);
    }
    x["values"] = vs;
    return x;
  }
  if (q.value)
    x["value"] = json_number(*q.value);
  else
    x["value"] = nullptr;
  if (exact) x["exact"] = q.value ? nlohmann::ordered_json(q.exact) : nlohmann::ordered_json(nullptr);
  if (q.interval) x["interval"] = {json_number(q.interval->first), json_number(q.interval->second)};
  else if (sampled) x["interval"] = nullptr;  // (no sampled run where the value is defined)
  return x;
}

void print_json(const Report& r, bool exact, bool full_stats, const nlohmann::ordered_json* traces) {
  std::cout << report_json(r, exact, full_stats, traces).dump() << "\n";
}

nlohmann::ordered_json report_json(const Report& r, bool exact, bool full_stats, const nlohmann::ordered_json* traces) {
  nlohmann::ordered_json j;
  j["program"] = r.program;
  j["final"] = json_number(r.final);
  j["blocked"] = json_number(r.blocked);
  j["cut"] = json_number(r.cut);
  if (exact) {
    j["final_exact"] = r.final_exact;
    j["blocked_exact"] = r.blocked_exact;
    j["cut_exact"] = r.cut_exact;
  }
  if (r.samples) j["samples"] = *r.samples;
  if (r.seed) j["seed"] = *r.seed;
  nlohmann::ordered_json qs = nlohmann::ordered_json::array();
  for (auto& q : r.queries) qs.push_back(query_json(q, exact, r.samples.has_value()));
  j["queries"] = qs;
  if (r.explain) j["explain"] = explain_json(*r.explain, exact);
  if (r.policy_value) {
    j["policy_value"] = json_number(*r.policy_value);
    if (exact) j["policy_value_exact"] = r.policy_value_exact;
  }
  j["stats"] = stats_json(r.stats, full_stats);
  if (traces) j["traces"] = *traces;
  return j;
}

std::string with_exact(double v, const std::string& ex, bool exact) {
  std::string s = support::fmt_num(v);
  if (exact && !ex.empty() && ex != s) s += "  (" + ex + ")";
  return s;
}

std::string dist_table(const projection::QueryResult& q, bool exact, const std::string& indent) {
  std::vector<std::string> vals, ps;
  size_t wv = 1, wp = 1;
  for (auto& e : q.values) {
    std::string p = with_exact(e.p, e.exact, exact);
    if (e.interval)
      p += fmt::format("  95% [{}, {}]", support::fmt_num(e.interval->first), support::fmt_num(e.interval->second));
    vals.push_back(e.value.text);
    ps.push_back(p);
    wv = std::max(wv, vals.back().size());
    wp = std::max(wp, p.size());
  }
  std::string out;
  for (size_t i = 0; i < q.values.size(); ++i) {
    // One '#' per 2.5% of probability, at least one for a value that occurs.
    double p = std::clamp(q.values[i].p, 0.0, 1.0);
    size_t bar = static_cast<size_t>(std::lround(p * 40));
    if (bar == 0 && p > 0) bar = 1;
    // Numbers right-aligned, constants left-aligned.
    std::string v = q.values[i].value.is_num ? fmt::format("{:>{}}", vals[i], wv) : fmt::format("{:<{}}", vals[i], wv);
    out += fmt::format("{}{}  {:<{}}  {}\n", indent, v, ps[i], wp, std::string(bar, '#'));
  }
  return out;
}

void print_text(const Report& r, const std::string& file, size_t nstarts, bool exact, bool stats) {
  std::cout << fmt::format("projection of '{}' in {} from {}{}\n", r.program, file,
                           nstarts == 0 ? std::string("the initial priors") : fmt::format("{} initial situation{}", nstarts, nstarts == 1 ? "" : "s"),
                           r.samples ? fmt::format(" ({} samples, seed {})", *r.samples, *r.seed) : "");
  std::cout << fmt::format("  final    {}\n", with_exact(r.final, r.final_exact, exact));
  std::cout << fmt::format("  blocked  {}\n", with_exact(r.blocked, r.blocked_exact, exact));
  std::cout << fmt::format("  cut      {}\n", with_exact(r.cut, r.cut_exact, exact));
  if (r.explain) std::cout << explain_text(*r.explain, exact);
  if (!r.queries.empty()) {
    size_t w = 4, wf = 7;
    for (auto& q : r.queries) w = std::max(w, q.name.size()), wf = std::max(wf, q.formula.size());
    std::cout << "queries\n";
    for (auto& q : r.queries) {
      const char* kind = q.distribution ? "distribution" : q.probability ? "probability" : "expectation";
      if (q.distribution) {
        std::cout << fmt::format("  {:<{}}  {:<{}}  {}{}\n", q.name, w, q.formula, wf, kind,
                                 q.undefined          ? "  none (the condition has probability 0)"
                                 : q.values.empty() ? "  none (no final run)"
                                                      : "");
        std::cout << dist_table(q, exact, "    ");
        continue;
      }
      std::string v = q.value ? with_exact(*q.value, q.exact, exact)
                              : q.undefined ? "none (the condition has probability 0)" : "none (no final run)";
      if (q.interval)
        v += fmt::format("  95% [{}, {}]", support::fmt_num(q.interval->first), support::fmt_num(q.interval->second));
      std::cout << fmt::format("  {:<{}}  {:<{}}  {:<11}  {}\n", q.name, w, q.formula, wf, kind, v);
    }
  }
  if (r.policy_value) std::cout << "policy value  " << with_exact(*r.policy_value, r.policy_value_exact, exact) << "\n";
  if (stats) {
    auto& s = r.stats;
    std::cout << fmt::format(
        "stats\n  configurations       {}\n  transitions          {}\n  merges               {}\n"
        "  peak configurations  {}{}\n  peak memory          {} KiB\n  interned terms       {}\n  interned states      {}\n"
        "  collected            {} in {} collections\n  seconds              {:.6f}\n",
        s.configurations, s.transitions, s.merges, s.peak_configurations,
        s.peak_config_bytes ? fmt::format(" ({} bytes each beyond state and program)",
                                          s.peak_config_bytes / std::max<uint64_t>(s.peak_configurations, 1))
                            : std::string(),
        s.peak_rss_kb, s.terms, s.states,
        s.collected, s.collections, s.seconds);
    if (s.decision_nodes || s.memo_hits)
      std::cout << fmt::format("  decision nodes       {}\n  memo hits            {}\n", s.decision_nodes, s.memo_hits);
  }
}


}  // namespace pg::cli
