#include "cli/explain_output.hpp"
#include "cli/json_number.hpp"

#include <fmt/format.h>

#include <cstdlib>

#include "cli/report_output.hpp"
#include "support/format.hpp"

namespace pg::cli {

namespace {

std::string loc_text(const support::Loc& l) {
  if (!l.known()) return "";
  return fmt::format("{}:{}:{}", support::sources().get(l.file).name, l.line, l.col);
}

nlohmann::ordered_json time_json(const std::string& t) {
  auto slash = t.find('/');
  double v = slash == std::string::npos ? std::strtod(t.c_str(), nullptr)
                                        : std::strtod(t.substr(0, slash).c_str(), nullptr) /
                                              std::strtod(t.substr(slash + 1).c_str(), nullptr);
  if (v == static_cast<double>(static_cast<int64_t>(v)) && v > -9e15 && v < 9e15) return static_cast<int64_t>(v);
  return json_number(v);
}

void put_loc(nlohmann::ordered_json& j, const support::Loc& l) {
  if (!l.known()) {
    j["file"] = nullptr;
    j["line"] = nullptr;
    j["col"] = nullptr;
    return;
  }
  j["file"] = support::sources().get(l.file).name;
  j["line"] = l.line;
  j["col"] = l.col;
}

}  // namespace

nlohmann::ordered_json explain_json(const projection::Explanation& x, bool exact) {
  nlohmann::ordered_json j;
  nlohmann::ordered_json blocked = nlohmann::ordered_json::array(), cut = nlohmann::ordered_json::array();
  for (auto& e : x.blocked) {
    nlohmann::ordered_json b;
    b["kind"] = e.key.kind;
    b["what"] = e.key.what;
    put_loc(b, e.key.loc);
    b["mass"] = json_number(e.mass);
    if (exact) b["exact"] = e.exact;
    nlohmann::ordered_json why = nlohmann::ordered_json::array();
    for (auto& w : e.why) {
      nlohmann::ordered_json y;
      y["register"] = w.key.reg;
      y["process"] = w.key.process.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(w.key.process);
      y["status"] = w.key.status;
      y["detail"] = w.key.detail;
      y["mass"] = json_number(w.mass);
      if (exact) y["exact"] = w.exact;
      why.push_back(y);
    }
    if (e.key.kind == "test") b["why"] = why;
    blocked.push_back(b);
  }
  for (auto& e : x.cut) {
    nlohmann::ordered_json c;
    c["reason"] = e.key.kind;
    c["what"] = e.key.what;
    put_loc(c, e.key.loc);
    c["time"] = time_json(e.key.time);
    c["mass"] = json_number(e.mass);
    if (exact) c["exact"] = e.exact;
    cut.push_back(c);
  }
  j["blocked"] = blocked;
  j["cut"] = cut;
  return j;
}

std::string explain_text(const projection::Explanation& x, bool exact) {
  std::string out = "explain\n";
  if (x.blocked.empty() && x.cut.empty()) return out + "  every run ends final\n";
  auto at = [](const support::Loc& l) { return l.known() ? "  (" + loc_text(l) + ")" : std::string(); };
  if (!x.blocked.empty()) out += "  blocked runs, waiting forever at:\n";
  for (auto& e : x.blocked) {
    std::string what = e.key.kind == "test"     ? "test " + e.key.what
                       : e.key.kind == "action" ? "action " + e.key.what + " (not possible)"
                                                : e.key.what;
    out += fmt::format("    {}  {}{}\n", with_exact(e.mass, e.exact, exact), what, at(e.key.loc));
    for (auto& w : e.why)
      out += fmt::format("      reg({}): {}{}: {} ({})\n", w.key.reg,
                         w.key.process.empty() ? std::string() : "'" + w.key.process + "' ", w.key.status,
                         w.key.detail, with_exact(w.mass, w.exact, exact));
  }
  if (!x.cut.empty()) out += "  cut runs, where they were:\n";
  for (auto& e : x.cut)
    out += fmt::format("    {}  {}{} at t={} (--{})\n", with_exact(e.mass, e.exact, exact), e.key.what,
                       at(e.key.loc), e.key.time, e.key.kind);
  return out;
}

}  // namespace pg::cli
