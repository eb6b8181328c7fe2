// The REPL's watched formulas (:watch F, :unwatch F): their beliefs are
// printed after every command that changes the belief.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "ast/term.hpp"
#include "support/diagnostics.hpp"

namespace pg::cli::repl {

struct Context;

// A formula of :watch: its text as typed and its canonical form.
struct Watch {
  std::string text;
  ast::T f = nullptr;
};

// ':watch F' (F = `arg`, typed in input `id`; empty: list the watched formulas).
bool watch(Context& cx, const std::string& arg, uint32_t id);
// ':unwatch F' (empty: every formula; errors at `at`).
bool unwatch(Context& cx, const std::string& arg, support::Loc at, uint32_t id);
// Drops watched formulas the domain no longer makes sense of (saying so).
void recheck_watches(Context& cx);
// Prints the watched beliefs (after a command that changed the belief).
void print_watches(Context& cx);
// The lines "  bel(F) = p" of the watched formulas.
void print_watch_lines(Context& cx);
// Adds "bel" (and under :exact "bel_exact") with the watched beliefs to an event object.
void add_watches(Context& cx, nlohmann::ordered_json& j);

}  // namespace pg::cli::repl
