#include "cli/repl_output.hpp"

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

namespace pg::cli::repl {

std::string in_repl_words(std::string msg) {
  // The command line's option, and the REPL's (cli/repl_project_options.hpp).
  static const std::string kOption = "--max-steps N", kRepl = "the option max_steps(N) of project(P, Options)";
  for (size_t at = msg.find(kOption); at != std::string::npos; at = msg.find(kOption, at + kRepl.size()))
    msg.replace(at, kOption.size(), kRepl);
  return msg;
}

void Output::diags(support::Diagnostics& ds) const {
  if (ds.all().empty()) return;
  std::cout.flush();
  ds.sort();
  std::string text;
  for (const support::Diagnostic& d : ds.all()) {
    support::Diagnostic own = d;
    own.message = in_repl_words(std::move(own.message));
    text += support::render(own, colour);
  }
  std::cerr << text;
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
