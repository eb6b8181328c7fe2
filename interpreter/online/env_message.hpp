// One line from an external environment (`pgolog run --env`, CLI.md):
// {"type":"reply","id":...,"value":...} or {"type":"time","t":...}, checked
// completely before anything of it reaches the interpreter.
#pragma once
#include <string>
#include <string_view>

#include "ast/term.hpp"
#include "support/num.hpp"

namespace pg::online {

struct EnvMessage {
  enum class Kind { Blank, Time, Reply, Bad };
  Kind kind = Kind::Blank;
  support::Num t;            // Time: finite
  ast::T reply = nullptr;    // Reply: reply(Id, Value)
  std::string why;           // Bad: what is wrong, e.g. "not valid JSON"
};

// Parses one line (without its newline). Blank lines are Kind::Blank. Bad:
// ill-formed UTF-8 (the offending byte and column named), not JSON, not an
// object with a string "type", a key given twice, an unknown type, a missing
// or ill-typed field, a number that is not finite or an integer outside the
// signed 64-bit range (anywhere in the line). Other keys are ignored.
EnvMessage parse_env_message(std::string_view line);

}  // namespace pg::online
