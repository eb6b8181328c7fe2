// With --format json a command that fails (exit 1) still leaves one JSON
// document on stdout, so that a JSON user always has something to parse:
// {"error": {"message": M, "file": F, "line": L, "col": C}, "errors": [...]}
// ("error" is the first error; "errors" all of them, in the order stderr
// shows them; file/line/col only when the error has a location). The
// diagnostics still go to stderr as text.
#pragma once
#include <string>

#include "support/diagnostics.hpp"

namespace pg::cli {

// Prints the errors of `diags` (sorted) as one JSON object; nothing when
// there is none.
void print_json_errors(support::Diagnostics& diags);
// Prints one error as the JSON object.
void print_json_error(const support::Loc& loc, const std::string& message);

}  // namespace pg::cli
