#include "cli/repl_output.hpp"

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

namespace pg::cli::repl {

void Output::diags(support::Diagnostics& ds) const {
  if (ds.all().empty()) return;
  std::cout.flush();
  ds.sort();
  std::cerr << support::render_all(ds, colour);
  std::cerr.flush();
}

void Output::error(support::Loc loc, const std::string& msg) const {
  support::Diagnostics ds;
  ds.error(loc, msg);
  diags(ds);
}

void Output::message(const std::string& msg) const {
  if (json)
    std::cout << nlohmann::ordered_json({{"message", msg}}).dump() << "\n";
  else
    std::cout << msg << "\n";
}

void Output::input_undone(support::Loc loc) const {
  support::Diagnostics n;
  n.note(loc, "the whole input is undone, the clauses before the error too");
  diags(n);
}

std::string configurations(size_t n) { return fmt::format("{} configuration{}", n, n == 1 ? "" : "s"); }

}  // namespace pg::cli::repl
