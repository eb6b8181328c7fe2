#include "cli/json_error.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "support/source.hpp"

namespace pg::cli {

namespace {

nlohmann::ordered_json error_json(const support::Loc& loc, const std::string& message) {
  nlohmann::ordered_json e;
  e["message"] = message;
  if (loc.known()) {
    e["file"] = support::sources().get(loc.file).name;
    e["line"] = loc.line;
    e["col"] = loc.col;
  }
  return e;
}

}  // namespace

void print_json_errors(support::Diagnostics& diags) {
  diags.sort();
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (auto& d : diags.all())
    if (d.severity == support::Severity::Error) all.push_back(error_json(d.loc, d.message));
  if (all.empty()) return;
  nlohmann::ordered_json j;
  j["error"] = all[0];
  j["errors"] = all;
  std::cout << j.dump() << "\n";
  std::cout.flush();
}

void print_json_error(const support::Loc& loc, const std::string& message) {
  support::Diagnostics ds;
  ds.error(loc, message);
  print_json_errors(ds);
}

}  // namespace pg::cli
