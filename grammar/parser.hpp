// The .pg parser (Boost.Spirit X3 inside; nothing of it leaks out).
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "grammar/syntax.hpp"
#include "support/diagnostics.hpp"

namespace pg::syntax {

// Parses every clause of source file `file_id` (already in support::sources()).
// Each clause is one term followed by an end '.' (a '.' followed by white
// space, '%' or end of input). Errors are added to `diags` as
// "expected ')'"-style messages with a location; after an error the parser
// resumes at the next clause end, so one mistake gives one error. Never throws,
// never overflows the stack (nesting deeper than kMaxDepth is an error).
// Returns the clauses that parsed.
std::vector<SynTerm> parse_file(uint32_t file_id, support::Diagnostics& diags);

// Parses exactly one term (no trailing '.' needed, one allowed), e.g. a
// --query formula given on the command line. Returns false (and diagnoses) on error.
bool parse_term(uint32_t file_id, SynTerm& out, support::Diagnostics& diags);

// For the REPL: true when `text` holds at least one complete clause, i.e. it
// ends (after optional white space and comments) with a clause-ending '.'
// outside quotes, strings and comments. "x is 0." yes, "prob(0." no,
// "p('a. b" no (unterminated quote).
// A '.' inside still-open brackets does not count ("prob(0." waits for more).
bool input_complete(std::string_view text);

// input_complete for text that arrives in pieces (the REPL's lines): the
// cost of add() is linear in the text added once it holds a newline (a
// partial last line is scanned again by each complete()).
class InputScanner {
 public:
  void add(std::string_view text);
  bool complete() const;
  void clear();

  struct State {
    int depth = 0;
    bool complete = false, in_comment = false, in_quote = false;
  };

 private:
  State st_;
  std::string tail_;  // the text after the last newline
};

// Deepest allowed nesting: brackets ( [ f( (checked before any recursion), and
// the depth of the built tree (operator chains count: `a & a & ...` with more
// than kMaxDepth operators is the same error).
inline constexpr int kMaxDepth = 1000;

}  // namespace pg::syntax
