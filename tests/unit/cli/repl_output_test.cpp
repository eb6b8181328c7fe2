// The REPL's words for the advice of messages (cli/repl_output.hpp): the
// command line's --max-steps N is the option max_steps(N) of
// project(P, Options) there (docs/repl.md); nothing else changes.
#include <catch2/catch.hpp>
#include <string>

#include "cli/repl_output.hpp"

using pg::cli::repl::in_repl_words;

TEST_CASE("in_repl_words names the REPL's option for --max-steps N", "[cli]") {
  CHECK(in_repl_words("no progress: while loop returns to the same configuration at time 0 without time passing "
                      "(an infinite loop; give --max-steps N to cut such runs)") ==
        "no progress: while loop returns to the same configuration at time 0 without time passing "
        "(an infinite loop; give the option max_steps(N) of project(P, Options) to cut such runs)");
  CHECK(in_repl_words("procedure 'loop/0' recurses (--max-steps N cuts such runs)") ==
        "procedure 'loop/0' recurses (the option max_steps(N) of project(P, Options) cuts such runs)");
  // Every occurrence, and a message without the option as it is.
  CHECK(in_repl_words("--max-steps N or --max-steps N") ==
        "the option max_steps(N) of project(P, Options) or the option max_steps(N) of project(P, Options)");
  CHECK(in_repl_words("division by zero in '1/0'") == "division by zero in '1/0'");
  CHECK(in_repl_words("") == "");
}
