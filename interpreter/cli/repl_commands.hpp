// The REPL's commands (CLI.md's REPL table): the clause commands (bel(F).
// do(A). observe(R). time(T). belief. project(P). run(P). solve(P, H, U).)
// and the meta commands (:load, :undo, :watch, ...), each a function, run by
// one dispatcher.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "cli/repl_session.hpp"
#include "grammar/syntax.hpp"

namespace pg::cli::repl {

enum class Cmd {
  // clauses
  Bel, Do, Observe, Time, Belief, Project, Run, Solve,
  // meta commands
  Help, Quit, Exact, Seed, Format, Reset, Undo, Watch, Unwatch, Load, Reload
};

// The command clause c calls, or none (a declaration, or no valid input).
std::optional<Cmd> clause_command(const syntax::SynTerm& c);

// The meta command named `name` (":load" or its short form ":l", ...), or none.
std::optional<Cmd> meta_command(const std::string& name);

// One command as typed.
struct Invocation {
  Cmd cmd = Cmd::Help;
  const syntax::SynTerm* clause = nullptr;  // a clause command: its clause
  std::string name, arg;                    // a meta command: its name and argument (trimmed)
  support::Loc name_loc, arg_loc;           // where they are (arg_loc = name_loc without an argument)
  uint32_t input = 0;                       // the input's source id
};

// Runs one command. False when it reported an error.
bool dispatch(Context& cx, const Invocation& inv);

// Runs the meta command line `line` (trimmed, starting with ':') of input `id`.
bool meta(Context& cx, const std::string& line, uint32_t id);

// `s` without the blanks (spaces, tabs, line ends) around it.
std::string trim(const std::string& s);

}  // namespace pg::cli::repl
