// Static checks of a loaded domain (pgolog check): names, arities, constant
// probabilities and weights, domains of values, ':=' placement, where
// bel/btest and solve may appear, process names sent to fork, loops that can
// never wait, and the GOLOG_rp restrictions on a belief-based main program.
// The passes are in passes.hpp, one file each.
#pragma once
#include <string>

#include "domain/domain.hpp"
#include "support/diagnostics.hpp"

namespace pg::check {

struct CheckOptions {
  std::string main = "main";
  bool require_main = false;  // report a missing main procedure
  // GOLOG_rp check of main: Auto = when main uses bel/btest or process/2
  // exists (pgolog check); Belief = when main uses bel/btest (project).
  enum class Rp { Off, Auto, Belief, On } rp = Rp::Auto;
  // Warnings for loops that never wait (loop_pass.cpp): in every procedure
  // (pgolog check), in those `main` and the process models reach (project,
  // run), or none (runs are cut after N steps: such loops are expected).
  enum class Loops { All, FromMain, Off } loops = Loops::All;
};

// Reports every problem found to `diags` (all of them, with locations).
void check_domain(const domain::Domain& d, support::Diagnostics& diags, const CheckOptions& opt);

// Checks one formula / numeric expression given outside the files (the REPL's arguments).
void check_expression(const domain::Domain& d, const syntax::SynTerm& t, support::Diagnostics& diags);
// Checks a projection query given outside the files (--query): an expression,
// or dist(E) / given(Q, G) (LANGUAGE.md §4). An atom that is no fluent is an
// unknown name (the query/2 names were tried first), with "did you mean".
void check_query(const domain::Domain& d, const syntax::SynTerm& t, support::Diagnostics& diags);
// Checks a --watch term: a formula (an unknown name is an undefined fluent).
void check_watch(const domain::Domain& d, const syntax::SynTerm& t, support::Diagnostics& diags);
// Checks one pair of --truth: Fluent = Value with a declared fluent and a
// value of its type (true/false, a number, an element of its domain).
void check_truth(const domain::Domain& d, const syntax::SynTerm& t, support::Diagnostics& diags);

// Checks a program given outside the files (REPL project(P) / run(P)); rp = GOLOG_rp restrictions.
void check_program_term(const domain::Domain& d, const syntax::SynTerm& t, bool rp, support::Diagnostics& diags);

// Where solve and its choice points may appear (solve_check.cpp): a choice
// point only inside a solve, solves not nested, no bel/btest in a utility.
// From `main` (through the procedures it calls) and the process models.
void check_solve(const domain::Domain& d, const std::string& main, support::Diagnostics& diags);
// The same for one program given outside the files.
void check_solve_program(const domain::Domain& d, const syntax::SynTerm& t, support::Diagnostics& diags);

// Whether the procedure `main` (transitively) uses bel, btest or solve.
bool uses_belief(const domain::Domain& d, const std::string& main);

// True when `t` denotes a formula (probability query) rather than a number.
bool is_formula(const domain::Domain& d, ast::T t);

}  // namespace pg::check
