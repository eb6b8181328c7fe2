// Where the REPL's results and diagnostics go: results on stdout (text, or
// one JSON object a line under ':format json'), diagnostics on stderr.
#pragma once
#include <string>

#include "support/diagnostics.hpp"
#include "support/format.hpp"
#include "support/weight.hpp"

namespace pg::cli::repl {

struct Output {
  bool colour = false;  // diagnostics in colour
  bool json = false;    // ':format json'

  // Prints `ds` (sorted) on stderr, after flushing stdout; nothing when empty.
  void diags(support::Diagnostics& ds) const;
  // Prints one error at `loc`.
  void error(support::Loc loc, const std::string& msg) const;
  // Prints a message line (or {"message": ...}).
  void message(const std::string& msg) const;
  // Prints a note at `loc` that the whole input is undone.
  void input_undone(support::Loc loc) const;
};

// A message of the engine, the walker or the checker in the REPL's words: the
// advice they give in command-line options ("give --max-steps N to cut such
// runs") names the REPL's option instead ("the option max_steps(N) of
// project(P, Options)"). Output::diags and Output::error print every
// message through it, and run(P) its events.
std::string in_repl_words(std::string msg);

// "1 configuration", "3 configurations".
std::string configurations(size_t n);

// A weight as the REPL shows it: "0.3", and under :exact "0.3 (3/10)" when
// the fraction reads differently.
template <class W>
std::string weight_text(const W& w, bool exact) {
  std::string t = support::fmt_num(support::to_double(w));
  if (exact) {
    std::string ex = support::exact_text(w);
    if (ex != t) t += " (" + ex + ")";
  }
  return t;
}

}  // namespace pg::cli::repl
